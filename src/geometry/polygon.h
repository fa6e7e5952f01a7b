#pragma once
/// @file Polygons as vertex lists (any frame, metres), closed implicitly
/// from the last vertex back to the first.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace laflector::geometry {

/// Point in polygon by the even-odd rule (a ray cast: self-intersecting and
/// concave polygons work); points on an edge may go either way; false for
/// fewer than three vertices.
inline bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace laflector::geometry
