#include "sim/person.h"

#include <algorithm>
#include <cmath>

#include "geometry/pose2.h"

namespace laflector::sim {

PathBuilder::PathBuilder(const Eigen::Vector2d& start, double t_start_s, double heading_rad)
    : p_(start), t_(t_start_s), heading_(heading_rad) {}

PathBuilder& PathBuilder::walkTo(const Eigen::Vector2d& p, double speed_mps) {
  const double len = (p - p_).norm();
  if (len < 1e-9 || speed_mps <= 0.0) return *this;
  Phase ph;
  ph.mode = Phase::Mode::kWalk;
  ph.t0_s = t_;
  ph.t1_s = t_ + len / speed_mps;
  ph.p0 = p_;
  ph.p1 = p;
  ph.heading_rad = std::atan2(p.y() - p_.y(), p.x() - p_.x());
  phases_.push_back(ph);
  p_ = p;
  t_ = ph.t1_s;
  heading_ = ph.heading_rad;
  return *this;
}

PathBuilder& PathBuilder::stand(double duration_s) {
  if (duration_s <= 0.0) return *this;
  phases_.push_back({Phase::Mode::kStand, t_, t_ + duration_s, p_, p_, heading_});
  t_ += duration_s;
  return *this;
}

PathBuilder& PathBuilder::sit(double duration_s) {
  if (duration_s <= 0.0) return *this;
  phases_.push_back({Phase::Mode::kSit, t_, t_ + duration_s, p_, p_, heading_});
  t_ += duration_s;
  return *this;
}

PathBuilder& PathBuilder::face(double heading_rad) {
  heading_ = heading_rad;
  return *this;
}

double Person::boundingRadius() const {
  const double amp = size.stride_m / (2.0 * geometry::kPi);
  const double legs = std::hypot(size.hip_half_width_m, amp) + size.leg_radius_m;
  return std::max(legs, size.torso_a_m) + sway_amplitude_m + 0.01;
}

namespace {

/// Hermite basis on one segment: position and d/dt at fraction u of [a, b].
void hermite(const PathSample& a, const PathSample& b, double t, Eigen::Vector2d& p, Eigen::Vector2d& v) {
  const double h = b.t_s - a.t_s;
  const double u = (t - a.t_s) / h, u2 = u * u, u3 = u2 * u;
  p = (2 * u3 - 3 * u2 + 1) * a.p + (u3 - 2 * u2 + u) * h * a.v + (-2 * u3 + 3 * u2) * b.p + (u3 - u2) * h * b.v;
  v = ((6 * u2 - 6 * u) * a.p + (3 * u2 - 4 * u + 1) * h * a.v + (-6 * u2 + 6 * u) * b.p + (3 * u2 - 2 * u) * h * b.v) /
      h;
}

/// Arc length of the curve from a.t_s to t (5-point Gauss-Legendre) [m].
double arcLength(const PathSample& a, const PathSample& b, double t) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                              0.2369268850561891};
  const double half = 0.5 * (t - a.t_s), mid = a.t_s + half;
  double len = 0.0;
  Eigen::Vector2d p, v;
  for (int i = 0; i < 5; ++i) {
    hermite(a, b, mid + half * x[i], p, v);
    len += w[i] * v.norm();
  }
  return len * half;
}

}  // namespace

void finishPath(std::vector<PathSample>& s) {
  const std::size_t n = s.size();
  if (n == 0) return;
  if (n == 1) {
    s[0].v.setZero();
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      if (k == 0) {
        s[k].v = (s[1].p - s[0].p) / (s[1].t_s - s[0].t_s);
      } else if (k + 1 == n) {
        s[k].v = (s[k].p - s[k - 1].p) / (s[k].t_s - s[k - 1].t_s);
      } else {
        // Derivative of the parabola through the three samples.
        const double h0 = s[k].t_s - s[k - 1].t_s, h1 = s[k + 1].t_s - s[k].t_s;
        const Eigen::Vector2d d0 = (s[k].p - s[k - 1].p) / h0, d1 = (s[k + 1].p - s[k].p) / h1;
        s[k].v = (h1 * d0 + h0 * d1) / (h0 + h1);
      }
    }
  }
  // Headings follow the motion; a slow (standing) person keeps the last one.
  constexpr double kMinSpeed = 0.2;
  int first_moving = -1;
  for (std::size_t k = 0; k < n && first_moving < 0; ++k)
    if (s[k].v.norm() > kMinSpeed) first_moving = static_cast<int>(k);
  double heading = first_moving >= 0 ? std::atan2(s[first_moving].v.y(), s[first_moving].v.x()) : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (s[k].v.norm() > kMinSpeed) heading = std::atan2(s[k].v.y(), s[k].v.x());
    s[k].heading_rad = heading;
  }
  s[0].walked_m = 0.0;
  for (std::size_t k = 1; k < n; ++k) s[k].walked_m = s[k - 1].walked_m + arcLength(s[k - 1], s[k], s[k].t_s);
}

void pathAt(const std::vector<PathSample>& s, double t, Eigen::Vector2d& p, Eigen::Vector2d& v, double* heading_rad,
            double* walked_m) {
  if (s.size() == 1 || t <= s.front().t_s) {
    p = s.front().p;
    v = s.size() == 1 ? Eigen::Vector2d::Zero() : s.front().v;
    if (heading_rad) *heading_rad = s.front().heading_rad;
    if (walked_m) *walked_m = 0.0;
    return;
  }
  if (t >= s.back().t_s) {
    p = s.back().p;
    v = s.back().v;
    if (heading_rad) *heading_rad = s.back().heading_rad;
    if (walked_m) *walked_m = s.back().walked_m;
    return;
  }
  const auto it = std::upper_bound(s.begin(), s.end(), t, [](double x, const PathSample& a) { return x < a.t_s; });
  const PathSample& b = *it;
  const PathSample& a = *(it - 1);
  hermite(a, b, t, p, v);
  const double u = (t - a.t_s) / (b.t_s - a.t_s);
  if (heading_rad) *heading_rad = geometry::wrapAngle(a.heading_rad + u * geometry::wrapAngle(b.heading_rad - a.heading_rad));
  if (walked_m) *walked_m = a.walked_m + arcLength(a, b, t);
}

BodyParts Person::atPath(double t) const {
  BodyParts b;
  if (t < path_from_s || t > path_until_s) return b;
  b.present = true;
  double heading = 0.0, walked = 0.0;
  pathAt(path, t, b.center, b.velocity, &heading, &walked);
  b.heading_rad = heading;
  const Eigen::Vector2d fwd(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  // The stride closes as the person slows down (feet together when standing).
  const double amp = size.stride_m / (2.0 * geometry::kPi);
  const double open = std::min(1.0, b.velocity.norm() / 0.4);
  const double stride_offset =
      open * amp * std::sin(gait_phase0_rad + 2.0 * geometry::kPi * walked / size.stride_m);
  b.torso = Ellipse{b.center, size.torso_a_m, size.torso_b_m, heading + 0.5 * geometry::kPi};
  b.legs[0] = Circle{b.center + size.hip_half_width_m * left + stride_offset * fwd, size.leg_radius_m};
  b.legs[1] = Circle{b.center - size.hip_half_width_m * left - stride_offset * fwd, size.leg_radius_m};
  return b;
}

BodyParts Person::at(double t) const {
  if (!path.empty()) return atPath(t);
  BodyParts b;
  if (phases.empty() || t < tStart() || t >= tEnd()) return b;
  // Distance walked before each phase drives the gait phase.
  double walked = 0.0;
  std::size_t k = 0;
  for (; k < phases.size(); ++k) {
    if (t < phases[k].t1_s) break;
    if (phases[k].mode == Phase::Mode::kWalk) walked += (phases[k].p1 - phases[k].p0).norm();
  }
  if (k == phases.size()) return b;
  const Phase& ph = phases[k];
  b.present = true;
  const double dt = ph.t1_s - ph.t0_s;
  const double u = dt > 0 ? (t - ph.t0_s) / dt : 0.0;
  b.center = ph.p0 + u * (ph.p1 - ph.p0);
  double heading = ph.heading_rad;
  // Turn smoothly into a new walking direction over the first 0.4 s.
  if (k > 0 && ph.mode == Phase::Mode::kWalk) {
    const double blend = std::min(1.0, (t - ph.t0_s) / 0.4);
    const double prev = phases[k - 1].heading_rad;
    heading = prev + blend * geometry::wrapAngle(ph.heading_rad - prev);
  }
  b.heading_rad = geometry::wrapAngle(heading);
  const Eigen::Vector2d fwd(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  double stride_offset = 0.0;
  // Each foot's offset A sin(phase) with A = stride / 2 pi: a foot's speed
  // over ground runs from 0 (stance) to twice the walking speed (swing).
  const double amp = size.stride_m / (2.0 * geometry::kPi);
  auto gait = [&](double s) { return amp * std::sin(gait_phase0_rad + 2.0 * geometry::kPi * s / size.stride_m); };
  const bool after_walk = k > 0 && phases[k - 1].mode == Phase::Mode::kWalk;
  if (ph.mode == Phase::Mode::kWalk) {
    b.velocity = (ph.p1 - ph.p0) / dt;
    walked += (b.center - ph.p0).norm();
    stride_offset = gait(walked);
    // Starting from rest the stride opens over the first 0.4 s (no jump of the feet).
    if (!after_walk) stride_offset *= std::min(1.0, (t - ph.t0_s) / 0.4);
  } else if (after_walk && t - ph.t0_s < 0.3) {
    // Coming to rest the feet close up over 0.3 s.
    stride_offset = gait(walked) * (1.0 - (t - ph.t0_s) / 0.3);
  }
  if (ph.mode == Phase::Mode::kStand) {
    // Small sway of a person standing still.
    const double w = 2.0 * geometry::kPi * (t - ph.t0_s) / sway_period_s;
    b.center += sway_amplitude_m * Eigen::Vector2d(std::sin(w), 0.5 * std::sin(1.3 * w));
  } else if (ph.mode == Phase::Mode::kSit) {
    b.sitting = true;
  }
  b.torso = Ellipse{b.center, size.torso_a_m, size.torso_b_m, heading + 0.5 * geometry::kPi};
  b.legs[0] = Circle{b.center + size.hip_half_width_m * left + stride_offset * fwd, size.leg_radius_m};
  b.legs[1] = Circle{b.center - size.hip_half_width_m * left - stride_offset * fwd, size.leg_radius_m};
  return b;
}

}  // namespace laflector::sim
