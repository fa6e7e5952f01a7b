#pragma once
// A furnished room, a robot driving through it and a person walking: scans
// rendered from the exact robot pose, wheel odometry with drift. Known
// answers for the platform tests.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/time.h"
#include "detection/synthetic_scene.h"
#include "sensors/odometry.h"

namespace laflector::platform::testscene {

inline detection::SyntheticScene furnishedRoom() {
  detection::SyntheticScene s = detection::SyntheticScene::room(-3, -4, 11, 9);
  for (const auto& c : std::vector<Eigen::Vector2d>{{2, -2.5}, {5, 4.0}, {8, -1}, {-1.5, 3}, {6.5, 1.5}, {9.5, 4}, {2, 7.5}})
    s.circles.push_back({c, 0.2});
  // A cupboard and a table top edge.
  s.walls.push_back({{3.5, -4}, {3.5, -3.2}});
  s.walls.push_back({{3.5, -3.2}, {5.0, -3.2}});
  s.walls.push_back({{5.0, -3.2}, {5.0, -4}});
  s.walls.push_back({{-3, 0.5}, {-2.2, 0.5}});
  return s;
}

/// The robot drives an S: forward with a yaw rate changing sign [m/s, rad/s].
inline geometry::Pose2 robotAt(double t) {
  // Integrated finely from the twist (v = 0.5, w = 0.25 sin(0.3 t)).
  geometry::Pose2 p(0, 0, 0);
  const double dt = 0.001;
  for (double s = 0; s < t - 1e-12; s += dt) {
    const double h = std::min(dt, t - s);
    const double w = 0.25 * std::sin(0.3 * (s + h / 2));
    p = p * geometry::Pose2(0.5 * h, 0, w * h);
  }
  return p;
}

struct RobotRun {
  std::vector<double> t;                 ///< scan times [s]
  std::vector<geometry::Pose2> truth;    ///< robot pose at each scan
  std::vector<sensors::Scan> scans;
  std::vector<sensors::OdometrySample> odometry;  ///< 50 Hz, drifting
};

/// `seconds` of driving, scans at 10 Hz from a laser mounted at `mount`.
/// Odometry: translation scaled by (1 + scale_error), yaw rate biased by
/// yaw_bias_radps (slip and a wrong wheel radius), integrated at 50 Hz.
inline RobotRun driveThrough(const detection::SyntheticScene& room, double seconds, const geometry::Pose2& mount,
                             double scale_error = 0.0, double yaw_bias_radps = 0.0, bool with_person = true) {
  RobotRun r;
  std::mt19937 rng(11);
  detection::SyntheticLidar lidar = detection::SyntheticLidar::make(541, geometry::degToRad(270), 15.0);
  lidar.sensor = "front";
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    const double t = 0.1 * k + 0.004;
    detection::SyntheticScene scene = room;
    if (with_person) scene.addLegs(Eigen::Vector2d(4.0 + 0.3 * t, -1.0 + 0.15 * t), 0.3);
    const geometry::Pose2 T = robotAt(t);
    lidar.T_world_sensor = T * mount;
    sensors::Scan s = detection::renderScan(scene, lidar, 1000 * kNsPerS + secondsToNs(t), rng);
    s.topic = "/front/scan";
    r.t.push_back(t);
    r.truth.push_back(T);
    r.scans.push_back(std::move(s));
  }
  geometry::Pose2 odo;
  geometry::Pose2 prev = robotAt(0);
  for (int k = 0; k * 0.02 <= seconds + 0.1; ++k) {
    const double t = 0.02 * k;
    const geometry::Pose2 now = robotAt(t);
    if (k > 0) {
      const geometry::Pose2 d = prev.inverse() * now;
      odo = odo * geometry::Pose2(d.x * (1 + scale_error), d.y * (1 + scale_error), d.yaw + yaw_bias_radps * 0.02);
    }
    prev = now;
    sensors::OdometrySample o;
    o.stamp_ns = o.header_stamp_ns = 1000 * kNsPerS + secondsToNs(t);
    o.frame_id = "odom";
    o.child_frame_id = "base_link";
    o.T_odom_base = odo;
    r.odometry.push_back(o);
  }
  return r;
}

}  // namespace laflector::platform::testscene

#include "mapping/static_map.h"

namespace laflector::platform::testscene {

inline double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// The room as a site map (5 cm cells): walls and furniture occupied, the
/// rest of the room free, outside unknown.
inline mapping::StaticMap roomMap(const detection::SyntheticScene& room, double x0, double y0, double x1, double y1) {
  mapping::StaticMap m = mapping::StaticMap::blank(x0 - 0.5, x1 + 0.5, y0 - 0.5, y1 + 0.5);
  for (int cy = 0; cy < m.sizeY(); ++cy)
    for (int cx = 0; cx < m.sizeX(); ++cx) {
      const Eigen::Vector2d c(m.xMin() + (cx + 0.5) * m.resolution(), m.yMin() + (cy + 0.5) * m.resolution());
      double d = 1e9;
      for (const auto& w : room.walls) d = std::min(d, segmentDistance(c, w.a, w.b));
      for (const auto& k : room.circles) d = std::min(d, std::abs((c - k.centre).norm() - k.radius_m));
      const bool inside = c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1;
      if (d <= 0.04) m.setCell(cx, cy, mapping::CellState::kOccupied);
      else if (inside) m.setCell(cx, cy, mapping::CellState::kFree);
    }
  return m;
}

}  // namespace laflector::platform::testscene
