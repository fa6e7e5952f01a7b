#pragma once
/// @file A simulated moving platform (a robot carrying the LiDARs): its true
/// motion along a route with rounded corners, and the wheel odometry it
/// reports, with a per-run scale and heading bias, random walk noise and
/// wheel slips.
///
/// Frames: the route and the true poses are T_site_base (site frame). The
/// odometry is T_odom_base with odom = the platform's pose at scenario time 0
/// (before that it stands still), so T_site_odom = truthAt(0).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "sensors/odometry.h"

namespace laflector::sim {

/// A route: a polyline (site frame) whose corners are replaced by circular
/// arcs, sampled densely by arc length.
class Route {
 public:
  Route() = default;
  /// `corners`: at least 2 points; `closed`: the last point joins the first.
  /// Corner arcs have radius `corner_radius_m` (clamped so that two arcs never
  /// overlap on one leg).
  Route(const std::vector<Eigen::Vector2d>& corners, bool closed, double corner_radius_m);
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  bool closed() const { return closed_; }
  /// Point and tangent heading at arc length s (wrapped on a closed route,
  /// clamped on an open one).
  Eigen::Vector2d point(double s_m) const;
  double heading(double s_m) const;
  /// The point `lateral_m` to the left of the route at s.
  Eigen::Vector2d offset(double s_m, double lateral_m) const;

 private:
  double wrap(double s_m) const;
  std::vector<double> s_;
  std::vector<Eigen::Vector2d> p_;
  std::vector<double> yaw_;
  bool closed_ = false;
};

/// One true state of the platform.
struct PlatformState {
  double t_s = 0.0;            ///< scenario time [s]
  geometry::Pose2 pose;        ///< T_site_base
  double s_m = 0.0;            ///< arc length along the route [m]
  double v_mps = 0.0;          ///< forward speed [m/s]
  double w_radps = 0.0;        ///< yaw rate [rad/s]
};

/// Wheel odometry errors. Increments of the true motion (forward d, yaw dth)
/// are reported as d' = d (1 + scale_bias) + N(0, d_sigma^2 |d|) and
/// dth' = dth + yaw_bias_per_m d + N(0, yaw_sigma^2 |d|); during a slip the
/// wheels spin: d' is further multiplied by slip_scale and the heading gains
/// slip_yaw_rate per second.
struct OdometryNoise {
  double scale_bias = 0.0;              ///< distance scale error (wheel radius) [-]
  double yaw_bias_rad_per_m = 0.0;      ///< heading drift per metre driven [rad/m]
  double d_sigma_m_per_sqrt_m = 0.005;  ///< distance random walk [m/sqrt(m)]
  double yaw_sigma_rad_per_sqrt_m = 0.003;  ///< heading random walk [rad/sqrt(m)]
  struct Slip {
    double t0_s = 0.0, t1_s = 0.0;      ///< scenario time [s]
    double scale = 1.4;                 ///< reported/true distance while slipping
    double yaw_rate_radps = 0.15;       ///< heading error added per second while slipping
  };
  std::vector<Slip> slips;
};

struct PlatformSpec {
  bool enabled = false;
  std::string base_frame = "base_link";  ///< the platform frame (odometry child frame)
  std::string odom_frame = "odom";
  std::string odometry_topic = "/odom";  ///< nav_msgs/Odometry in scans.bag
  bool odometry = true;                  ///< false: the platform reports no odometry at all
  double odometry_rate_hz = 50.0;
  OdometryNoise noise;
  Route route;
  /// True states every 1/truth_rate_hz from t = 0 to the scenario's end (the
  /// platform stands at states.front() before t = 0).
  std::vector<PlatformState> states;
  double truth_rate_hz = 200.0;

  /// T_site_base at scenario time t (linear between states, clamped at the ends).
  geometry::Pose2 poseAt(double t_s) const;
  /// Forward speed and yaw rate at t.
  void velocityAt(double t_s, double& v_mps, double& w_radps) const;
};

/// A speed profile along the route: the platform starts at s0 at rest at t0,
/// accelerates at accel_mps2 to cruise_mps, brakes to a stop for each
/// (t_stop, duration) in `stops`, and keeps going until t_end; corner speed
/// is limited so that the yaw rate stays below max_yaw_rate_radps.
struct DriveProfile {
  double s0_m = 0.0;
  double t_start_s = 1.0;
  double cruise_mps = 0.6;
  double accel_mps2 = 0.5;
  double max_yaw_rate_radps = 0.6;
  std::vector<std::pair<double, double>> stops;  ///< (start time [s], duration [s])
};

/// Integrates `profile` along `route` from t = 0 to t_end_s at `rate_hz`.
std::vector<PlatformState> drive(const Route& route, const DriveProfile& profile, double t_end_s, double rate_hz);

/// The wheel odometry over scenario time [t0_s, t1_s) at spec.odometry_rate_hz
/// (t = 0 is epoch_ns; samples before 0 report the identity, the platform is
/// parked), deterministic given `seed`. Empty when spec.odometry is false.
/// Each sample: T_odom_base as reported, forward speed and yaw rate, frames
/// spec.odom_frame -> spec.base_frame, stamps = header = record time, and a
/// diagonal covariance growing with the distance driven.
std::vector<sensors::OdometrySample> simulateOdometry(const PlatformSpec& spec, double t0_s, double t1_s, int64_t epoch_ns,
                                             uint64_t seed);

}  // namespace laflector::sim
