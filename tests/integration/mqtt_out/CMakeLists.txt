# laflector-report --mqtt against a real mosquitto restarted mid-run.
laflector_add_test(mqtt_out_test SOURCES mqtt_out_test.cpp
  DEPS laflector::mqtt laflector::lcm_types PkgConfig::MOSQUITTO nlohmann_json::nlohmann_json TIMEOUT 120)
target_include_directories(mqtt_out_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/mqtt)
add_dependencies(mqtt_out_test laflector-report)
