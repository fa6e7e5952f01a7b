#pragma once
/// @file Ray traversal of a regular 2-D grid (Amanatides-Woo), shared by the
/// static map and the evidence grid.

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace laflector::mapping {

/// Visits the cells (cx, cy) of the grid with lower-left corner (x_min,
/// y_min), cell size res and nx x ny cells that the segment a->b crosses, in
/// order, with the distance from a at which the ray enters each; stops when
/// fn(cx, cy, t) returns false. Cells outside the grid are visited too (the
/// caller checks); the walk is bounded by the grid's size.
template <typename Fn>
void traverseGrid(double x_min, double y_min, double res, int nx, int ny, const Eigen::Vector2d& a,
                  const Eigen::Vector2d& b, Fn&& fn) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  double gx = (a.x() - x_min) / res, gy = (a.y() - y_min) / res;
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  if (len < 1e-12) {
    fn(cx, cy, 0.0);
    return;
  }
  const Eigen::Vector2d u = d / len;
  const int sx = u.x() > 0 ? 1 : -1, sy = u.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = u.x() != 0 ? res / std::abs(u.x()) : inf;
  const double tdy = u.y() != 0 ? res / std::abs(u.y()) : inf;
  double tmx = u.x() != 0 ? ((sx > 0 ? (cx + 1 - gx) : (gx - cx)) * res) / std::abs(u.x()) : inf;
  double tmy = u.y() != 0 ? ((sy > 0 ? (cy + 1 - gy) : (gy - cy)) * res) / std::abs(u.y()) : inf;
  double t = 0.0;
  const int max_steps = 4 * (nx + ny) + 8;
  for (int k = 0; k < max_steps; ++k) {
    if (!fn(cx, cy, t)) return;
    if (tmx < tmy) {
      t = tmx;
      tmx += tdx;
      cx += sx;
    } else {
      t = tmy;
      tmy += tdy;
      cy += sy;
    }
    if (t > len) return;
  }
}

}  // namespace laflector::mapping
