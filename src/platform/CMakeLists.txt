# The moving platform: its pose in the site frame at any scan stamp (odometry
# interpolation; later scan matching and map localization). No LCM inside.
laflector_add_library(platform
  SOURCES pose_provider.cpp platform_poses.cpp scan_matcher.cpp motion_watch.cpp map_localizer.cpp pose_eval.cpp
  DEPS laflector::mapping laflector::sensors laflector::site laflector::geometry laflector::common Eigen3::Eigen)
# MRPT's ICP through liblaflector_mrpt.so (src/mrpt_module).
target_link_libraries(laflector_platform PRIVATE laflector::mrpt_client opencv_core opencv_imgproc)
