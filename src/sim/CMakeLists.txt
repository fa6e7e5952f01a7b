laflector_add_library(sim
  SOURCES world.cpp raycast.cpp person.cpp platform.cpp scenario.cpp trajectories.cpp simulate.cpp
  DEPS laflector::mapping laflector::sensors laflector::site laflector::common laflector::geometry laflector::lcm_types Eigen3::Eigen)
# scans.bag is written once sensors::Ros1BagWriter is implemented.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/sensors/ros1_bag_writer.cpp)
  target_compile_definitions(laflector_sim PRIVATE LAFLECTOR_SIM_HAVE_BAG=1)
endif()
