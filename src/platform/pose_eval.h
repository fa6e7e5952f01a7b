#pragma once
/// @file Platform pose error against ground truth: estimated poses (the
/// tracker's --platform-poses-csv) against gt_platform.csv (laflector-sim),
/// both `t,x,y,yaw_rad`; the truth is interpolated on SE(2) to each
/// estimate's t.

#include <string>
#include <vector>

#include "geometry/pose2.h"

namespace laflector::platform {

struct StampedPose {
  double t = 0;  ///< [s]
  geometry::Pose2 pose;
};

/// Reads `t,x,y,yaw_rad` (header required); throws InputError naming the
/// file and line on anything else.
std::vector<StampedPose> readPosesCsv(const std::string& path);

struct PoseErrors {
  int compared = 0;          ///< estimates inside the truth's time span
  double median_m = 0, p95_m = 0, max_m = 0;
  double median_deg = 0, p95_deg = 0, max_deg = 0;
};

/// Errors of `estimate` against `truth` (time order); estimates outside the
/// truth's span are not compared.
PoseErrors poseErrors(const std::vector<StampedPose>& estimate, const std::vector<StampedPose>& truth);

}  // namespace laflector::platform
