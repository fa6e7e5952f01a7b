#pragma once
/// @file Calibration outputs and inputs on disk: the fused static map (ROS
/// map_server PNG + YAML, and an MRPT .gridmap.gz), a PNG of all sensors'
/// static points overlaid in the site frame, and floor plans to align to.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/calibrator.h"
#include "calibration/static_environment.h"
#include "geometry/pose2.h"

namespace laflector::calibration {

/// Occupied cells of a map_server map (image + YAML with image, resolution,
/// origin [x, y, yaw], negate, occupied_thresh, free_thresh), site frame.
struct FloorPlan {
  std::vector<Eigen::Vector2d> occupied_m;
  double resolution_m = 0.05;
};
/// Throws ConfigError (bad YAML keys) or InputError (missing/unreadable image).
FloorPlan loadFloorPlan(const std::string& yaml_path);

struct FusedMapFiles {
  std::string png, yaml, gridmap;
};

/// Occupancy grid of every sensor's static view in the site frame: occupied
/// where a static point falls, free along the beam before it, unknown
/// elsewhere. Writes DIR/map.png + DIR/map.yaml (map_server convention) and
/// DIR/map.gridmap.gz (MRPT COccupancyGridMap2D); creates DIR.
FusedMapFiles writeFusedMap(const std::vector<const StaticEnvironment*>& envs,
                            const std::vector<geometry::Pose2>& T_site_sensor, const std::string& dir,
                            double resolution_m = 0.05);

/// PNG of every sensor's static points in the site frame, one colour per
/// sensor, with each sensor's pose and name, a 1 m grid and a legend. With
/// `quality` (one per sensor), the poses of an ambiguous sensor that are not
/// ruled out (up to 3) are drawn too, its points pale and its name with a
/// question mark, and every sensor that is not well constrained gets a line
/// at the bottom saying so and what to record.
void writeOverlayPng(const std::vector<const StaticEnvironment*>& envs, const std::vector<std::string>& names,
                     const std::vector<geometry::Pose2>& T_site_sensor, const std::string& path,
                     int max_side_px = 1400, const std::vector<SensorQuality>* quality = nullptr);

}  // namespace laflector::calibration
