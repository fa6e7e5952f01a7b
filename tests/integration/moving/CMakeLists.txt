find_package(nlohmann_json 3 REQUIRED)
laflector_add_test(moving_detection_test SOURCES moving_detection_test.cpp
  DEPS laflector::testing nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(moving_detection_test laflector-sim laflector-tracker laflector-eval)
