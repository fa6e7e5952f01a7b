#pragma once
/// @file Is a sensor of a static site moving? Each check compares the
/// sensor's scan with its scan of check_period_s before, in two ways that
/// must agree: (1) the background does not settle: few beams kept their
/// range (a static sensor's walls return the same ranges whoever walks
/// past; a moving sensor's do not), and (2) scan matching finds motion
/// (MRPT ICP, scan-to-scan, sensor frame: displaced by more than
/// min_motion_m or min_turn_deg, or no match at all). Either alone misleads:
/// people covering a static sensor's view change most beams, and ICP slides
/// along a corridor. The sensor is moving once moving_checks checks in a
/// row said so (a one-off bump is one jump, then stillness: the
/// bumped-sensor guard's business, not this).

#include <cstdint>
#include <memory>
#include <string>

#include "sensors/scan.h"

namespace laflector::platform {

struct MotionWatchOptions {
  double check_period_s = 0.5;  ///< scan-to-scan over this interval [s]
  double min_motion_m = 0.08;   ///< displacement over one period that counts as motion [m]
  double min_turn_deg = 3.0;    ///< rotation over one period that counts as motion [deg]
  int moving_checks = 3;        ///< consecutive moving checks before the verdict
  double min_goodness = 0.5;    ///< a check whose match explains less counts as motion (the scene changed wholesale)
  /// Beams returning within max(still_abs_m, still_rel * range) of their
  /// range one period before are still; fewer than this fraction of the
  /// beams returning in both scans: the background did not settle.
  double max_still_fraction = 0.35;
  double still_abs_m = 0.05;
  double still_rel = 0.01;
  int min_points = 40;          ///< fewer returns: no check
};

class MotionWatch {
 public:
  explicit MotionWatch(MotionWatchOptions options = {});
  ~MotionWatch();
  MotionWatch(MotionWatch&&) noexcept;
  MotionWatch& operator=(MotionWatch&&) noexcept;
  /// One scan (stamp order). Returns true when this scan made the verdict
  /// "moving" (once; moving() stays true afterwards).
  bool add(const sensors::Scan& scan);
  bool moving() const { return moving_; }
  /// Motion found by the last check [m, deg] (for messages).
  double lastMotionM() const { return last_motion_m_; }
  double lastTurnDeg() const { return last_turn_deg_; }
  double lastStillFraction() const { return last_still_; }
  double periodS() const { return options_.check_period_s; }
  int64_t checks() const { return checks_; }

 private:
  struct Impl;
  MotionWatchOptions options_;
  std::unique_ptr<Impl> impl_;
  bool moving_ = false;
  int streak_ = 0;
  int64_t checks_ = 0;
  double last_motion_m_ = 0, last_turn_deg_ = 0, last_still_ = 1;
};

/// "sensor NAME is moving: declare a platform (site key 'platform:', docs/platform.md)".
std::string movingSensorMessage(const std::string& sensor, const MotionWatch& watch);

}  // namespace laflector::platform
