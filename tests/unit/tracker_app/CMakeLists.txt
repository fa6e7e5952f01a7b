laflector_add_test(tracker_app_test SOURCES pipeline_test.cpp scan_history_test.cpp
  DEPS laflector::tracker_app laflector::sensors_live laflector::detection)
