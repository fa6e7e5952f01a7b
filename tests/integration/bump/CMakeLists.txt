if(TARGET laflector-calibrate AND TARGET laflector-tracker)
  laflector_add_test(bump_app_test SOURCES bump_app_test.cpp
    DEPS laflector::site laflector::eval nlohmann_json::nlohmann_json TIMEOUT 600)
  add_dependencies(bump_app_test laflector-calibrate laflector-sim laflector-tracker)
endif()
