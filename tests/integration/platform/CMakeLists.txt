laflector_add_test(moving_platform_test SOURCES moving_platform_test.cpp
  DEPS laflector::tracker_app laflector::platform laflector::mapping laflector::detection laflector::sensors laflector::common TIMEOUT 300)
add_dependencies(moving_platform_test laflector-tracker)
target_include_directories(moving_platform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
laflector_add_test(robot_scenarios_test SOURCES robot_scenarios_test.cpp
  DEPS laflector::platform laflector::sim TIMEOUT 300)
laflector_add_test(live_platform_test SOURCES live_platform_test.cpp
  DEPS laflector::tracker_app laflector::platform laflector::detection laflector::mapping TIMEOUT 120)
target_include_directories(live_platform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
