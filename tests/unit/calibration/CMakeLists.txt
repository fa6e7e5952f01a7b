laflector_add_test(calibration_test SOURCES calibration_test.cpp synthetic_site.cpp
  DEPS laflector::calibration Ceres::ceres TIMEOUT 300)
laflector_add_test(calibration_sim_layouts_test SOURCES sim_layouts_test.cpp sim_calibration.cpp
  DEPS laflector::calibration laflector::sim TIMEOUT 600)
laflector_add_test(calibration_bump_sim_test SOURCES bump_sim_test.cpp
  DEPS laflector::calibration laflector::sim laflector::mapping TIMEOUT 300)
laflector_add_test(calibration_hard_layouts_test SOURCES hard_layouts_test.cpp hard_layouts.cpp sim_calibration.cpp
  DEPS laflector::calibration laflector::sim TIMEOUT 600)
