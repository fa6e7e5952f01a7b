# Multi-target tracking in the site frame (no LCM inside). MRPT only in
# particle_filter.cpp.
laflector_add_library(tracking
  SOURCES tracker_options.cpp hungarian.cpp track_filter.cpp particle_filter.cpp tracker.cpp fixed_lag_smoother.cpp identity_repair.cpp
  DEPS laflector::assignment laflector::common Eigen3::Eigen)
target_link_libraries(laflector_tracking PRIVATE mrpt::bayes mrpt::random)
