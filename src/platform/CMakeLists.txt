# The moving platform: its pose in the site frame at any scan stamp (odometry
# interpolation; later scan matching and map localization). No LCM inside.
laflector_add_library(platform
  SOURCES pose_provider.cpp platform_poses.cpp
  DEPS laflector::sensors laflector::site laflector::geometry laflector::common Eigen3::Eigen)
