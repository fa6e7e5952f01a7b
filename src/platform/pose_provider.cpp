#include "platform/pose_provider.h"

#include <algorithm>
#include <cmath>

#include "common/time.h"

namespace laflector::platform {

std::string poseStatusName(PoseStatus s) {
  switch (s) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kExtrapolated: return "extrapolated";
    case PoseStatus::kNoPose: return "no_pose";
    case PoseStatus::kLost: return "lost";
    case PoseStatus::kPoor: return "poor";
  }
  return "no_pose";
}

void addQualitySecond(std::vector<QualitySecond>& seconds, int64_t stamp_ns, double q, bool lost) {
  const int64_t sec = stamp_ns >= 0 ? stamp_ns / kNsPerS : (stamp_ns - kNsPerS + 1) / kNsPerS;
  if (seconds.empty() || seconds.back().second != sec) seconds.push_back({sec, 0.0, 0, false});
  QualitySecond& qs = seconds.back();
  qs.quality = (qs.quality * qs.scans + q) / (qs.scans + 1);
  ++qs.scans;
  qs.lost = lost;
}

PlatformPose FixedPoseProvider::poseAt(int64_t stamp_ns) {
  PlatformPose p;
  p.stamp_ns = stamp_ns;
  p.T_site_platform = T_;
  p.status = PoseStatus::kOk;
  return p;
}

namespace {

/// SE(2) exponential of the twist (vx, vy, w) over unit time.
geometry::Pose2 expSe2(double vx, double vy, double w) {
  if (std::abs(w) < 1e-9) return geometry::Pose2(vx, vy, w);
  const double s = std::sin(w), c = std::cos(w);
  const double a = s / w, b = (1.0 - c) / w;
  return geometry::Pose2(a * vx - b * vy, b * vx + a * vy, w);
}

/// SE(2) logarithm: the twist (vx, vy, w) whose exponential is p.
Eigen::Vector3d logSe2(const geometry::Pose2& p) {
  const double w = p.yaw;
  if (std::abs(w) < 1e-9) return {p.x, p.y, w};
  const double s = std::sin(w), c = std::cos(w);
  const double a = s / w, b = (1.0 - c) / w;
  const double det = a * a + b * b;
  return {(a * p.x + b * p.y) / det, (-b * p.x + a * p.y) / det, w};
}

}  // namespace

geometry::Pose2 interpolate(const geometry::Pose2& a, const geometry::Pose2& b, double f) {
  const Eigen::Vector3d xi = logSe2(a.inverse() * b);
  return a * expSe2(f * xi.x(), f * xi.y(), f * xi.z());
}

OdometryPoseProvider::OdometryPoseProvider(OdometryInterpolationOptions options,
                                           std::optional<geometry::Pose2> initial_pose, std::string description)
    : options_(options), initial_pose_(initial_pose), description_(std::move(description)) {}

void OdometryPoseProvider::addOdometry(const sensors::OdometrySample& s) {
  if (!samples_.empty()) {
    const int64_t last = samples_.back().stamp_ns;
    if (s.stamp_ns == last) {
      skips_.skip("duplicated odometry stamp", std::to_string(s.stamp_ns) + " ns");
      return;
    }
    if (s.stamp_ns < last) {
      skips_.skip("out-of-order odometry", std::to_string(s.stamp_ns) + " ns is before " + std::to_string(last) + " ns");
      return;
    }
  }
  if (!T_site_odom_) T_site_odom_ = initial_pose_ ? *initial_pose_ * s.T_odom_base.inverse() : geometry::Pose2();
  samples_.push_back(s);
}

void OdometryPoseProvider::forgetBefore(int64_t t) {
  // Forget what lies keep_s behind the newest stamp asked for (compacting now and then).
  const int64_t keep_from = t - secondsToNs(options_.keep_s);
  while (begin_ + 2 < samples_.size() && samples_[begin_ + 1].stamp_ns < keep_from) ++begin_;
  if (begin_ > 4096 && begin_ * 2 > samples_.size()) {
    samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(begin_));
    begin_ = 0;
  }
}

PlatformPose OdometryPoseProvider::poseAt(int64_t t) {
  PlatformPose out;
  out.stamp_ns = t;
  if (t > newest_query_ns_) {
    newest_query_ns_ = t;
    forgetBefore(t);
  }
  if (begin_ >= samples_.size()) return out;
  const auto first = samples_.begin() + static_cast<std::ptrdiff_t>(begin_);
  const auto it = std::lower_bound(first, samples_.end(), t,
                                   [](const sensors::OdometrySample& s, int64_t v) { return s.stamp_ns < v; });
  const int64_t max_extra = secondsToNs(options_.max_extrapolation_s);
  geometry::Pose2 T_odom;
  const sensors::OdometrySample* cov_from = nullptr;
  if (it != samples_.end() && it->stamp_ns == t) {
    T_odom = it->T_odom_base;
    cov_from = &*it;
    out.status = PoseStatus::kOk;
  } else if (it == samples_.end() || it == first) {
    // Outside the samples: a short constant-velocity extrapolation.
    const sensors::OdometrySample& s = it == first ? *first : samples_.back();
    const double dt = nsToSeconds(t - s.stamp_ns);
    if (std::abs(t - s.stamp_ns) > max_extra) return out;
    double vx = s.vx_mps, vy = s.vy_mps, wz = s.wz_radps;
    if (vx == 0.0 && vy == 0.0 && wz == 0.0 && samples_.size() - begin_ >= 2) {
      // No twist in the source (/tf): the motion between the two nearest samples.
      const auto& a = it == first ? *first : samples_[samples_.size() - 2];
      const auto& b = it == first ? *(first + 1) : samples_.back();
      const Eigen::Vector3d xi = logSe2(a.T_odom_base.inverse() * b.T_odom_base) / nsToSeconds(b.stamp_ns - a.stamp_ns);
      vx = xi.x();
      vy = xi.y();
      wz = xi.z();
    }
    T_odom = s.T_odom_base * expSe2(vx * dt, vy * dt, wz * dt);
    cov_from = &s;
    out.status = PoseStatus::kExtrapolated;
  } else {
    const sensors::OdometrySample& a = *(it - 1);
    const sensors::OdometrySample& b = *it;
    if (b.stamp_ns - a.stamp_ns > secondsToNs(options_.max_gap_s)) return out;  // odometry dropped out here
    const double f = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    T_odom = interpolate(a.T_odom_base, b.T_odom_base, f);
    cov_from = f < 0.5 ? &a : &b;
    out.status = PoseStatus::kOk;
  }
  out.T_site_platform = *T_site_odom_ * T_odom;
  if (cov_from) {
    // Rotate the (x, y) block into the site frame.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R.topLeftCorner<2, 2>() = T_site_odom_->rotation();
    out.covariance = R * cov_from->covariance * R.transpose();
  }
  return out;
}

}  // namespace laflector::platform
