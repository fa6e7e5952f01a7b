#pragma once
/// @file Two VisibilityOracles.
///
/// ScanVisibility answers from each sensor's latest scan: the beams towards a
/// point show whether it is in clear view (they pass beyond it), occupied
/// (one ends on it), or hidden (they end in front: furniture, a wall, another
/// person). It needs no map and sees every occluder, static or moving.
///
/// GeometricVisibility answers from sensor poses, fields of view and ranges,
/// other tracks as round occluders, and an optional static-map test; for
/// sources that deliver detections but no scans (DETECTIONS_<name>).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "geometry/pose2.h"
#include "sensors/scan.h"
#include "tracking/visibility.h"

namespace laflector::fusion {

struct VisibilityOptions {
  double person_radius_m = 0.2;   ///< half-width of a person in the scan plane [m]
  double range_margin_m = 0.3;    ///< a beam ending within this of the point "hits" it [m]
};

class ScanVisibility final : public tracking::VisibilityOracle {
 public:
  explicit ScanVisibility(std::vector<geometry::Pose2> T_site_sensor, VisibilityOptions options = {});
  /// The latest scan of sensor i (kept by pointer, not copied). `person_beams`
  /// (optional, one per beam): 1 where a return may be a person (foreground
  /// or background not yet known), 0 where it is known static structure. A
  /// point whose beams end on static structure only is reported kFree: a
  /// person cannot stand inside a wall, so a track there is not held.
  void setScan(int sensor, std::shared_ptr<const sensors::Scan> scan,
               std::shared_ptr<const std::vector<uint8_t>> person_beams = nullptr);
  tracking::Visibility query(int sensor, const Eigen::Vector2d& p_site, const std::vector<Eigen::Vector2d>& targets,
                             int self) const override;
  /// A new pose of sensor i (recalibrated in place).
  void setPose(int sensor, const geometry::Pose2& T_site_sensor);

 private:
  std::vector<geometry::Pose2> T_sensor_site_;
  std::vector<std::shared_ptr<const sensors::Scan>> scans_;
  std::vector<std::shared_ptr<const std::vector<uint8_t>>> person_beams_;
  VisibilityOptions options_;
};

struct SensorGeometry {
  geometry::Pose2 T_site_sensor;
  double angle_min_rad = -geometry::kPi;  ///< field of view, sensor frame [rad]
  double angle_max_rad = geometry::kPi;
  double range_max_m = 10.0;
};

class GeometricVisibility final : public tracking::VisibilityOracle {
 public:
  /// `blocked(a, b)`: the static map blocks the segment a -> b (site frame);
  /// may be empty (no static occluders).
  GeometricVisibility(std::vector<SensorGeometry> sensors,
                      std::function<bool(const Eigen::Vector2d&, const Eigen::Vector2d&)> blocked = {},
                      VisibilityOptions options = {});
  tracking::Visibility query(int sensor, const Eigen::Vector2d& p_site, const std::vector<Eigen::Vector2d>& targets,
                             int self) const override;

 private:
  std::vector<SensorGeometry> sensors_;
  std::function<bool(const Eigen::Vector2d&, const Eigen::Vector2d&)> blocked_;
  VisibilityOptions options_;
};

}  // namespace laflector::fusion
