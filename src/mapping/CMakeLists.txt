laflector_add_library(mapping
  SOURCES background_model.cpp static_map.cpp evidence_grid.cpp
  DEPS laflector::common laflector::geometry laflector::sensors laflector::site Eigen3::Eigen
       laflector::mrpt_client opencv_core)
# MRPT's log-odds tables (header-only) for the evidence grid; the grid files
# and pictures go through liblaflector_mrpt.so (src/mrpt_module).
target_include_directories(laflector_mapping SYSTEM PRIVATE $<TARGET_PROPERTY:mrpt::maps,INTERFACE_INCLUDE_DIRECTORIES>)
