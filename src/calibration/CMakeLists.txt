laflector_add_library(calibration
  SOURCES static_environment.cpp likelihood_field.cpp correlative_search.cpp people.cpp
          cost_functions.cpp calibrator.cpp landscape.cpp bump_check.cpp
  DEPS laflector::mapping laflector::sensors laflector::geometry laflector::common Ceres::ceres Eigen3::Eigen)
# The app's job (file I/O, pictures, MRPT grid, LCM): kept out of the core.
laflector_add_library(calibration_job
  SOURCES map_io.cpp calibrate_job.cpp
  DEPS laflector::calibration laflector::site laflector::sensors laflector::lcm_types
       laflector::mrpt_client opencv_core opencv_imgproc nlohmann_json::nlohmann_json)
