#pragma once
#include "common/time.h"
#include <cstdlib>
#include <algorithm>
#include <utility>
/// @file The platform's pose in the site frame at any scan stamp.
///
/// Sensors on a moving platform (site key `platform:`) are placed per scan:
/// T_site_sensor = T_site_platform(scan stamp) * T_platform_sensor (the
/// mount). A PoseProvider gives T_site_platform; where it comes from is the
/// provider's business: wheel odometry interpolated to the stamp
/// (OdometryPoseProvider), scan matching, localization in the site's map.
/// Callers feed it what they have (odometry samples, scans with their
/// mounts) in time order and ask for the pose at each scan's stamp.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/skip_counter.h"
#include "geometry/pose2.h"
#include "sensors/odometry.h"
#include "sensors/scan.h"

namespace laflector::platform {

enum class PoseStatus {
  kOk,            ///< known at the stamp (interpolated, matched, localized)
  kExtrapolated,  ///< predicted a little past the newest input (live odometry lag)
  kNoPose,        ///< nothing to tell yet (before the first input, or input stopped)
  kLost,          ///< localization lost: the pose is not to be trusted
  /// Ego-motion poor: no trusted scan match for a while, the pose follows
  /// the motion prior alone (its covariance grows). Scans are still placed
  /// (tracking goes on in what is then the platform's own frame, with the
  /// platform's unknown motion in each track's prediction), but nothing may
  /// learn "what stays put" from them and users are told.
  kPoor,
};
/// "ok", "extrapolated", "no_pose", "lost", "poor".
std::string poseStatusName(PoseStatus s);

struct PlatformPose {
  int64_t stamp_ns = 0;
  geometry::Pose2 T_site_platform;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, yaw); zero = unknown
  PoseStatus status = PoseStatus::kNoPose;
  /// Localization quality in [0, 1] (1 = every return explained); -1 where
  /// the provider has no such figure (odometry).
  double quality = -1.0;
  /// Covariance of (x, y, yaw) of the platform's motion from the previous
  /// scan to this one (platform frame): how unsure the ego-motion of this
  /// step is; zero = known (odometry interpolation, a parked platform).
  Eigen::Matrix3d step_covariance = Eigen::Matrix3d::Zero();
  bool usable() const {
    return status == PoseStatus::kOk || status == PoseStatus::kExtrapolated || status == PoseStatus::kPoor;
  }
};

/// One second's localization / ego-motion quality (mean over its scans).
struct QualitySecond {
  int64_t second = 0;     ///< floor(stamp / 1 s)
  double quality = 0.0;   ///< mean quality [0, 1]
  int scans = 0;
  bool lost = false;      ///< lost (map) or poor (scan matching) at the end of the second
};

/// Adds one scan's quality to the per-second list (stamp order).
void addQualitySecond(std::vector<QualitySecond>& seconds, int64_t stamp_ns, double quality, bool lost);

class PoseProvider {
 public:
  virtual ~PoseProvider() = default;
  /// One odometry sample (stamp order; older or duplicated stamps are counted and dropped).
  virtual void addOdometry(const sensors::OdometrySample& /*sample*/) {}
  /// One scan of site sensor `sensor`, mounted at T_platform_sensor on the
  /// platform, before poseAt(scan.stamp_ns). Scan matchers use it.
  virtual void addScan(int /*sensor*/, const sensors::Scan& /*scan*/, const geometry::Pose2& /*T_platform_sensor*/) {}
  /// The platform's site pose at `stamp_ns`.
  virtual PlatformPose poseAt(int64_t stamp_ns) = 0;
  /// e.g. "wheel odometry (nav_msgs/Odometry on /odom of x.bag), interpolated".
  virtual std::string describe() const = 0;
  /// The quality figure per second, where the provider has one (scan
  /// matching, map localization); nullptr otherwise.
  virtual const std::vector<QualitySecond>* qualitySeconds() const { return nullptr; }
  const SkipCounter& skips() const { return skips_; }

 protected:
  SkipCounter skips_{"platform", 3};
};

/// A platform that does not move (a parked robot declared with `platform: {}`
/// and no odometry): always at its initial pose.
class FixedPoseProvider : public PoseProvider {
 public:
  explicit FixedPoseProvider(geometry::Pose2 T_site_platform) : T_(T_site_platform) {}
  PlatformPose poseAt(int64_t stamp_ns) override;
  std::string describe() const override { return "a parked platform (no odometry)"; }

 private:
  geometry::Pose2 T_;
};

struct OdometryInterpolationOptions {
  /// Two samples further apart than this are not interpolated between (the
  /// odometry dropped out): kNoPose in the gap [s].
  double max_gap_s = 1.0;
  /// Past the newest (or before the oldest) sample the pose is extrapolated
  /// with the sample's velocity for at most this long, kExtrapolated [s].
  double max_extrapolation_s = 0.25;
  /// Samples older than this behind the newest stamp asked for are
  /// forgotten (memory bound; callers ask in stamp order) [s].
  double keep_s = 30.0;
};

/// Wheel odometry, interpolated to each stamp: T_site_platform(t) =
/// T_site_odom * T_odom_base(t), T_odom_base(t) interpolated on SE(2)
/// between the two samples around t (constant velocity in the first
/// sample's frame). T_site_odom puts the first sample at `initial_pose`
/// (absent: the site frame is the odometry frame).
class OdometryPoseProvider : public PoseProvider {
 public:
  OdometryPoseProvider(OdometryInterpolationOptions options, std::optional<geometry::Pose2> initial_pose,
                       std::string description);
  void addOdometry(const sensors::OdometrySample& sample) override;
  PlatformPose poseAt(int64_t stamp_ns) override;
  std::string describe() const override { return description_; }
  std::size_t samples() const { return samples_.size(); }

 private:
  const OdometryInterpolationOptions options_;
  std::optional<geometry::Pose2> initial_pose_;
  std::optional<geometry::Pose2> T_site_odom_;
  std::string description_;
  std::vector<sensors::OdometrySample> samples_;  ///< stamp order
  std::size_t begin_ = 0;                         ///< first kept sample
  int64_t newest_query_ns_ = INT64_MIN;
  void forgetBefore(int64_t t);
};

/// T_a(f) between a (f = 0) and b (f = 1): a * (f * log(a^-1 b)), with the
/// relative motion taken as a constant twist.
geometry::Pose2 interpolate(const geometry::Pose2& a, const geometry::Pose2& b, double f);

/// Sets out.T_site_platform and out.status from an estimated trajectory
/// (stamp-sorted vector or deque of (stamp_ns, pose)): the pose at t interpolated between its neighbours (kOk), or
/// the nearest end within 0.25 s (kExtrapolated); false, `out` untouched, otherwise.
template <class Trajectory>
bool poseOnTrajectory(const Trajectory& trajectory, int64_t t, PlatformPose& out) {
  if (trajectory.empty()) return false;
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                             [](const std::pair<int64_t, geometry::Pose2>& a, int64_t v) { return a.first < v; });
  if (it != trajectory.end() && it->first == t) {
    out.T_site_platform = it->second;
    out.status = PoseStatus::kOk;
  } else if (it != trajectory.end() && it != trajectory.begin()) {
    const auto& a = *(it - 1);
    const auto& b = *it;
    out.T_site_platform =
        interpolate(a.second, b.second, static_cast<double>(t - a.first) / static_cast<double>(b.first - a.first));
    out.status = PoseStatus::kOk;
  } else {
    const auto& a = it == trajectory.end() ? trajectory.back() : trajectory.front();
    if (std::abs(t - a.first) > secondsToNs(0.25)) return false;
    out.T_site_platform = a.second;
    out.status = PoseStatus::kExtrapolated;
  }
  return true;
}

}  // namespace laflector::platform
