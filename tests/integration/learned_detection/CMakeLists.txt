find_package(nlohmann_json 3 REQUIRED)
laflector_add_test(learned_detection_test SOURCES detect_app_test.cpp learned_real_test.cpp
  DEPS laflector::detection laflector::sensors nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(learned_detection_test laflector-detect laflector-eval laflector-train)
