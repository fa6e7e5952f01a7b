laflector_add_test(moving_platform_test SOURCES moving_platform_test.cpp
  DEPS laflector::tracker_app laflector::platform laflector::mapping laflector::detection laflector::sensors laflector::common TIMEOUT 300)
add_dependencies(moving_platform_test laflector-tracker)
target_include_directories(moving_platform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
