laflector_add_test(web_app_test SOURCES web_app_test.cpp DEPS laflector::lcm_types lcm::lcm nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(web_app_test laflector-web)
laflector_add_test(web_browser_test SOURCES web_browser_test.cpp
  DEPS laflector::lcm_types lcm::lcm nlohmann_json::nlohmann_json TIMEOUT 240)
add_dependencies(web_browser_test laflector-web laflector-sim laflector-tracker laflector-map)
