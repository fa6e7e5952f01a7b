#include "sim/platform.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/time.h"
#include "sim/rng.h"

namespace laflector::sim {
namespace {

using Eigen::Vector2d;

constexpr double kRouteStepM = 0.01;

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

Route::Route(const std::vector<Vector2d>& corners, bool closed, double radius) : closed_(closed) {
  const std::size_t n = corners.size();
  if (n < 2 || (closed && n < 3)) throw ConfigError("route: needs at least 2 points (3 when closed)");
  // Per corner: where its arc starts and ends, its centre and signed turn.
  struct Arc {
    Vector2d from, to, centre;
    double turn = 0.0, r = 0.0;
  };
  std::vector<Arc> arcs(n);
  for (std::size_t i = 0; i < n; ++i) {
    Arc& a = arcs[i];
    a.from = a.to = a.centre = corners[i];
    if (!closed && (i == 0 || i + 1 == n)) continue;
    const Vector2d& prev = corners[(i + n - 1) % n];
    const Vector2d& next = corners[(i + 1) % n];
    const Vector2d u1 = (corners[i] - prev).normalized(), u2 = (next - corners[i]).normalized();
    a.turn = std::atan2(cross(u1, u2), u1.dot(u2));
    if (std::abs(a.turn) < 1e-6) continue;
    const double room = 0.45 * std::min((corners[i] - prev).norm(), (next - corners[i]).norm());
    a.r = std::min(radius, room / std::tan(0.5 * std::abs(a.turn)));
    const double T = a.r * std::tan(0.5 * std::abs(a.turn));
    a.from = corners[i] - T * u1;
    a.to = corners[i] + T * u2;
    const Vector2d left(-u1.y(), u1.x());
    a.centre = a.from + (a.turn > 0 ? 1.0 : -1.0) * a.r * left;
  }
  auto push = [&](const Vector2d& p, double yaw) {
    if (!p_.empty()) {
      const double ds = (p - p_.back()).norm();
      if (ds < 1e-9) return;
      s_.push_back(s_.back() + ds);
    } else {
      s_.push_back(0.0);
    }
    p_.push_back(p);
    yaw_.push_back(yaw);
  };
  auto straight = [&](const Vector2d& a, const Vector2d& b) {
    const double len = (b - a).norm();
    if (len < 1e-9) return;
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int k = std::max(1, static_cast<int>(std::ceil(len / kRouteStepM)));
    for (int j = 0; j <= k; ++j) push(a + (b - a) * (static_cast<double>(j) / k), yaw);
  };
  auto arc = [&](const Arc& a) {
    if (a.r <= 0.0) return;
    const double a0 = std::atan2(a.from.y() - a.centre.y(), a.from.x() - a.centre.x());
    const int k = std::max(1, static_cast<int>(std::ceil(a.r * std::abs(a.turn) / kRouteStepM)));
    const double yaw0 = std::atan2(a.centre.y() - a.from.y(), a.centre.x() - a.from.x()) -
                        (a.turn > 0 ? 0.5 : -0.5) * geometry::kPi;
    for (int j = 0; j <= k; ++j) {
      const double f = static_cast<double>(j) / k;
      const double ang = a0 + f * a.turn;
      push(a.centre + a.r * Vector2d(std::cos(ang), std::sin(ang)), geometry::wrapAngle(yaw0 + f * a.turn));
    }
  };
  const std::size_t legs = closed ? n : n - 1;
  for (std::size_t i = 0; i < legs; ++i) {
    const Arc& a = arcs[i];
    const Arc& b = arcs[(i + 1) % n];
    if (i == 0 && closed) arc(a);
    straight(a.to, b.from);
    if (closed ? i + 1 < n : i + 1 < legs) arc(b);
  }
  if (closed) straight(p_.back(), p_.front());
}

double Route::wrap(double s) const {
  const double L = length();
  if (L <= 0.0) return 0.0;
  if (closed_) {
    s = std::fmod(s, L);
    return s < 0 ? s + L : s;
  }
  return std::clamp(s, 0.0, L);
}

Vector2d Route::point(double s) const {
  if (p_.empty()) return {0, 0};
  s = wrap(s);
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  if (it == s_.begin()) return p_.front();
  if (it == s_.end()) return p_.back();
  const std::size_t i = static_cast<std::size_t>(it - s_.begin());
  const double f = (s - s_[i - 1]) / (s_[i] - s_[i - 1]);
  return p_[i - 1] + f * (p_[i] - p_[i - 1]);
}

double Route::heading(double s) const {
  if (yaw_.empty()) return 0.0;
  s = wrap(s);
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  if (it == s_.begin()) return yaw_.front();
  if (it == s_.end()) return yaw_.back();
  const std::size_t i = static_cast<std::size_t>(it - s_.begin());
  const double f = (s - s_[i - 1]) / (s_[i] - s_[i - 1]);
  return geometry::wrapAngle(yaw_[i - 1] + f * geometry::wrapAngle(yaw_[i] - yaw_[i - 1]));
}

Vector2d Route::offset(double s, double lateral) const {
  const double h = heading(s);
  return point(s) + lateral * Vector2d(-std::sin(h), std::cos(h));
}

geometry::Pose2 PlatformSpec::poseAt(double t) const {
  if (states.empty()) return {};
  if (t <= states.front().t_s) return states.front().pose;
  if (t >= states.back().t_s) return states.back().pose;
  const double k = (t - states.front().t_s) * truth_rate_hz;
  const std::size_t i = std::min(states.size() - 2, static_cast<std::size_t>(k));
  const double f = std::clamp(k - static_cast<double>(i), 0.0, 1.0);
  const geometry::Pose2& a = states[i].pose;
  const geometry::Pose2& b = states[i + 1].pose;
  return geometry::Pose2(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.yaw + f * geometry::wrapAngle(b.yaw - a.yaw));
}

void PlatformSpec::velocityAt(double t, double& v, double& w) const {
  v = w = 0.0;
  if (states.empty() || t < states.front().t_s || t > states.back().t_s) return;
  const double k = (t - states.front().t_s) * truth_rate_hz;
  const std::size_t i = std::min(states.size() - 1, static_cast<std::size_t>(std::llround(k)));
  v = states[i].v_mps;
  w = states[i].w_radps;
}

std::vector<PlatformState> drive(const Route& route, const DriveProfile& pr, double t_end, double rate_hz) {
  std::vector<PlatformState> out;
  const double dt = 1.0 / rate_hz;
  double s = pr.s0_m, v = 0.0;
  // Curvature ahead limits the speed (yaw rate = v * curvature).
  auto cornerLimit = [&](double s_at) {
    double lim = pr.cruise_mps;
    for (double ds = 0.0; ds <= 1.0; ds += 0.05) {
      const double k = std::abs(geometry::wrapAngle(route.heading(s_at + ds + 0.05) - route.heading(s_at + ds))) / 0.05;
      if (k > 1e-6) lim = std::min(lim, pr.max_yaw_rate_radps / k);
    }
    return lim;
  };
  const std::size_t n = static_cast<std::size_t>(std::floor(t_end * rate_hz + 1e-9)) + 1;
  out.reserve(n);
  double prev_yaw = route.heading(s);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    PlatformState st;
    st.t_s = t;
    st.s_m = s;
    const double yaw = route.heading(s);
    st.pose = geometry::Pose2(route.point(s).x(), route.point(s).y(), yaw);
    st.v_mps = v;
    st.w_radps = k == 0 ? 0.0 : geometry::wrapAngle(yaw - prev_yaw) / dt;
    prev_yaw = yaw;
    out.push_back(st);
    bool stopped = t < pr.t_start_s;
    for (const auto& [t0, d] : pr.stops) stopped = stopped || (t >= t0 && t < t0 + d);
    const double target = stopped ? 0.0 : cornerLimit(s);
    v += std::clamp(target - v, -pr.accel_mps2 * dt, pr.accel_mps2 * dt);
    v = std::max(0.0, v);
    if (!route.closed()) v = std::min(v, std::max(0.0, (route.length() - s) / dt));
    s += v * dt;
  }
  return out;
}

std::vector<sensors::OdometrySample> simulateOdometry(const PlatformSpec& spec, double t0, double t1, int64_t epoch_ns,
                                             uint64_t seed) {
  std::vector<sensors::OdometrySample> out;
  if (!spec.odometry || spec.states.empty() || !(spec.odometry_rate_hz > 0)) return out;
  Rng rng(seed);
  const OdometryNoise& nz = spec.noise;
  const int64_t period = static_cast<int64_t>(std::llround(1e9 / spec.odometry_rate_hz));
  const int64_t t0_ns = static_cast<int64_t>(std::ceil(t0 * spec.odometry_rate_hz - 1e-9)) * period;
  const int64_t t1_ns = secondsToNs(t1);
  geometry::Pose2 odom;  // T_odom_base as reported
  std::size_t i = 0;     // next truth step to integrate
  double last_v = 0.0, last_w = 0.0, driven = 0.0;
  for (int64_t t_ns = t0_ns; t_ns < t1_ns; t_ns += period) {
    const double t = nsToSeconds(t_ns);
    // Integrate every truth step that ends at or before t.
    double d_sum = 0.0, th_sum = 0.0, dt_sum = 0.0;
    while (i + 1 < spec.states.size() && spec.states[i + 1].t_s <= t + 1e-9) {
      const PlatformState& a = spec.states[i];
      const PlatformState& b = spec.states[i + 1];
      const geometry::Pose2 rel = a.pose.inverse() * b.pose;
      const double d = rel.x, dth = rel.yaw, ad = std::abs(d);
      double d_rep = d * (1.0 + nz.scale_bias) + rng.normal(0.0, nz.d_sigma_m_per_sqrt_m * std::sqrt(ad));
      double th_rep = dth + nz.yaw_bias_rad_per_m * ad + rng.normal(0.0, nz.yaw_sigma_rad_per_sqrt_m * std::sqrt(ad));
      for (const auto& sl : nz.slips) {
        if (a.t_s >= sl.t0_s && a.t_s < sl.t1_s && ad > 0.0) {
          d_rep *= sl.scale;
          th_rep += sl.yaw_rate_radps * (b.t_s - a.t_s);
        }
      }
      odom = odom * geometry::Pose2(d_rep, rel.y, th_rep);
      driven += std::abs(d_rep);
      d_sum += d_rep;
      th_sum += th_rep;
      dt_sum += b.t_s - a.t_s;
      ++i;
    }
    if (dt_sum > 0) {
      last_v = d_sum / dt_sum;
      last_w = th_sum / dt_sum;
    } else if (t < 0) {
      last_v = last_w = 0.0;
    }
    sensors::OdometrySample o;
    o.stamp_ns = o.header_stamp_ns = o.record_stamp_ns = epoch_ns + t_ns;
    o.frame_id = spec.odom_frame;
    o.child_frame_id = spec.base_frame;
    o.T_odom_base = odom;
    o.vx_mps = last_v;
    o.wz_radps = last_w;
    // What a wheel odometry driver claims: variance growing with the distance driven.
    const double var_xy = 1e-4 + 2.5e-4 * driven, var_yaw = 1e-5 + 3e-5 * driven;
    o.covariance = Eigen::Vector3d(var_xy, var_xy, var_yaw).asDiagonal();
    out.push_back(o);
  }
  return out;
}

}  // namespace laflector::sim
