if(TARGET laflector-calibrate AND TARGET laflector-tracker)
  laflector_add_test(bump_app_test SOURCES bump_app_test.cpp
    DEPS laflector::site laflector::eval nlohmann_json::nlohmann_json TIMEOUT 600)
  add_dependencies(bump_app_test laflector-calibrate laflector-sim laflector-tracker)
endif()
if(TARGET laflector_tracker_app AND TARGET laflector_calibration_job)
  laflector_add_test(bump_live_test SOURCES bump_live_test.cpp
    DEPS laflector::tracker_app laflector::calibration_job laflector::node laflector::sim laflector::sensors TIMEOUT 300)
endif()
if(TARGET laflector_tracker_app AND TARGET laflector_calibration_job)
  laflector_add_test(bump_real_test SOURCES bump_real_test.cpp
    DEPS laflector::tracker_app laflector::calibration_job laflector::sensors TIMEOUT 300)
endif()
