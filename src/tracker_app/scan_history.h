#pragma once
/// @file The scans behind the tracker's updates of the last few seconds, to
/// judge a smoothed hidden row against what the sensors saw at its time
/// (tracking::FixedLagSmoother::setHiddenCheck). Fed in update order by
/// whoever runs the smoother, on that thread (the offline runner's output
/// stage, the viewer), so any --threads gives the same answers.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "fusion/visibility_oracles.h"
#include "geometry/pose2.h"
#include "sensors/scan.h"

namespace laflector::tracker_app {

struct UpdateEvent;

/// One released scan as the tracker used it (UpdateEvent's scan fields).
struct PastScan {
  int64_t stamp_ns = 0;
  int sensor = -1;
  std::shared_ptr<const sensors::Scan> scan;                 ///< null: the update had no scan
  std::shared_ptr<const std::vector<uint8_t>> person_beams;  ///< may be null
  std::optional<geometry::Pose2> T_site_sensor;              ///< a sensor on a moving platform
};

class ScanHistory {
 public:
  /// @param T_site_sensor the site's sensor poses; @param keep_s scans older
  /// than the newest added minus keep_s are forgotten (a smoother releases
  /// rows up to 2 lags old: give it more than that).
  ScanHistory(std::vector<geometry::Pose2> T_site_sensor, fusion::VisibilityOptions options, double keep_s);
  /// The scan of an update (nothing when it had none), in update order.
  void add(const PastScan& s);
  static PastScan of(const UpdateEvent& ev);
  /// Whether the site point p_site [m] was seen through at stamp_ns by the
  /// newest scan of each sensor at that time: some sensor had it in view
  /// and none had a beam ending on it or in front of it (the tracker's
  /// occlusion test, fusion::ScanVisibility). False without such scans.
  bool seenThrough(int64_t stamp_ns, const Eigen::Vector2d& p_site) const;
  std::size_t held() const;
  /// The most scans held at once, and the most memory they kept alive at
  /// once [bytes] (ranges, intensities, person flags, the Scan itself).
  std::size_t maxHeld() const { return max_held_; }
  std::size_t maxBytes() const { return max_bytes_; }

 private:
  static std::size_t bytesOf(const PastScan& s);
  std::vector<std::deque<PastScan>> per_sensor_;  ///< time order
  std::size_t held_ = 0, bytes_ = 0, max_held_ = 0, max_bytes_ = 0;
  int64_t keep_ns_;
  int64_t newest_ns_ = 0;
  mutable fusion::ScanVisibility vis_;
};

}  // namespace laflector::tracker_app
