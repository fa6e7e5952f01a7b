laflector_add_library(mapping
  SOURCES background_model.cpp static_map.cpp evidence_grid.cpp
  DEPS laflector::common laflector::geometry laflector::sensors laflector::site Eigen3::Eigen
       mrpt::maps opencv_core opencv_imgcodecs)
