#include "platform/motion_watch.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <optional>

#include "common/time.h"
#include "geometry/pose2.h"
#include "mrpt_module/client.h"

namespace laflector::platform {

// MRPT's ICP (mrpt_module) is loaded at the first match: a static site's
// sensors settle and never need it.
struct MotionWatch::Impl {
  std::optional<mrpt_module::Icp> icp;
  bool has_reference = false;
  std::vector<float> reference_ranges;  ///< NaN where no return
  float reference_angle_min = 0, reference_increment = 0;
  int64_t reference_ns = 0;
  mrpt_module::Icp& matcher() {
    if (!icp) {
      mrpt_module::IcpOptions o;
      o.max_iterations = 40;
      o.threshold_dist = 0.6;
      o.threshold_ang = 0.0;
      o.smallest_threshold_dist = 0.05;
      o.skip_cov_calculation = true;
      o.corresponding_points_decimation = 1;
      icp.emplace(o);
    }
    return *icp;
  }
};

MotionWatch::MotionWatch(MotionWatchOptions options) : options_(options), impl_(std::make_unique<Impl>()) {}
MotionWatch::~MotionWatch() = default;
MotionWatch::MotionWatch(MotionWatch&&) noexcept = default;
MotionWatch& MotionWatch::operator=(MotionWatch&&) noexcept = default;

bool MotionWatch::add(const sensors::Scan& scan) {
  if (moving_) return false;
  if (impl_->has_reference && scan.stamp_ns - impl_->reference_ns < secondsToNs(options_.check_period_s) &&
      scan.stamp_ns >= impl_->reference_ns)
    return false;
  std::vector<float> ranges(scan.size(), std::numeric_limits<float>::quiet_NaN());
  int n = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.isReturn(i)) continue;
    ranges[i] = scan.ranges_m[i];
    ++n;
  }
  if (n < options_.min_points) return false;
  bool verdict = false;
  if (impl_->has_reference && scan.stamp_ns > impl_->reference_ns) {  // (time going back: start again)
    ++checks_;
    int both = 0, still = 0;
    if (impl_->reference_ranges.size() == ranges.size())
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const float a = ranges[i], b = impl_->reference_ranges[i];
        if (std::isnan(a) || std::isnan(b)) continue;
        ++both;
        still += std::abs(a - b) <= std::max(options_.still_abs_m, options_.still_rel * a);
      }
    last_still_ = both > 0 ? static_cast<double>(still) / both : 0.0;
    const bool unsettled = last_still_ < options_.max_still_fraction;
    // Scan matching only when the background did not settle: a settled
    // check is "not moving" whatever the match says (the two must agree),
    // and the match is most of the cost (a static site's sensors settle).
    bool moved = false;
    if (unsettled) {
      // The returns as points (as Scan::point() computes them), only for a
      // match: a settled check needs none.
      auto points = [](const std::vector<float>& rs, float angle_min, float increment) {
        sensors::Scan s;
        s.angle_min_rad = angle_min;
        s.angle_increment_rad = increment;
        s.ranges_m = rs;
        std::vector<float> xy;
        for (std::size_t i = 0; i < rs.size(); ++i) {
          if (std::isnan(rs[i])) continue;
          const Eigen::Vector2d p = s.point(i);
          xy.push_back(static_cast<float>(p.x()));
          xy.push_back(static_cast<float>(p.y()));
        }
        return xy;
      };
      mrpt_module::PointMap reference, current;
      reference.assign(points(impl_->reference_ranges, impl_->reference_angle_min, impl_->reference_increment));
      current.assign(points(ranges, scan.angle_min_rad, scan.angle_increment_rad));
      const mrpt_module::IcpResult d = impl_->matcher().align(reference, current, 0, 0, 0);
      last_motion_m_ = std::hypot(d.x, d.y);
      last_turn_deg_ = geometry::radToDeg(std::abs(d.phi));
      moved = d.goodness < options_.min_goodness || last_motion_m_ > options_.min_motion_m ||
              last_turn_deg_ > options_.min_turn_deg;
    } else {
      last_motion_m_ = 0.0;
      last_turn_deg_ = 0.0;
    }
    streak_ = moved ? streak_ + 1 : 0;
    if (streak_ >= options_.moving_checks) {
      moving_ = true;
      verdict = true;
    }
  }
  impl_->has_reference = true;
  impl_->reference_ranges = std::move(ranges);
  impl_->reference_angle_min = scan.angle_min_rad;
  impl_->reference_increment = scan.angle_increment_rad;
  impl_->reference_ns = scan.stamp_ns;
  return verdict;
}

std::string movingSensorMessage(const std::string& sensor, const MotionWatch& w) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                " (over the last %.1f s only %.0f%% of its beams kept their range, and scan matching moved it %.2f m, %.1f deg)",
                w.periodS(), 100.0 * w.lastStillFraction(), w.lastMotionM(), w.lastTurnDeg());
  return "sensor " + sensor + " is moving: declare a platform (site key 'platform:', docs/platform.md)" + buf;
}

}  // namespace laflector::platform
