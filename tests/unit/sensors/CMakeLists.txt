laflector_add_test(scan_test SOURCES scan_test.cpp lcm_scan_codec_test.cpp DEPS laflector::sensors)
laflector_add_test(lcm_live_source_test SOURCES lcm_live_source_test.cpp sim_room_test.cpp
  DEPS laflector::sensors_live TIMEOUT 120)
add_dependencies(lcm_live_source_test laflector-node)
laflector_add_test(recording_readers_test
  SOURCES ros1_bag_test.cpp lcm_log_source_test.cpp ros2_rawlog_test.cpp
  DEPS laflector::sensors lcm::lcm SQLite::SQLite3 TIMEOUT 120)
laflector_add_test(hwdriver_source_test SOURCES hwdriver_source_test.cpp
  DEPS laflector::sensors_live TIMEOUT 120)
laflector_add_test(fuzz_corpus_test SOURCES fuzz_corpus_test.cpp DEPS laflector::sensors TIMEOUT 120)
target_include_directories(fuzz_corpus_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
laflector_add_test(site_resolver_test SOURCES site_resolver_test.cpp DEPS laflector::sensors)
laflector_add_test(odometry_test SOURCES odometry_test.cpp DEPS laflector::sensors lcm::lcm SQLite::SQLite3 mrpt::obs)
