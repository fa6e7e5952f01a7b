#include "detection/leg_pairing.h"

#include <algorithm>

namespace laflector::detection {

std::vector<std::pair<std::size_t, std::size_t>> pairClosest(const std::vector<Eigen::Vector2d>& centres, double max_m,
                                                             std::vector<bool>& used) {
  struct Pair {
    double d;
    std::size_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < centres.size(); ++a) {
    for (std::size_t b = a + 1; b < centres.size(); ++b) {
      const double d = (centres[a] - centres[b]).norm();
      if (d <= max_m) pairs.push_back({d, a, b});
    }
  }
  // Stable: equal distances keep index order, as the heuristic always did.
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  used.assign(centres.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    used[p.a] = used[p.b] = true;
    out.emplace_back(p.a, p.b);
  }
  return out;
}

Eigen::Vector2d movedAlongRay(const Eigen::Vector2d& p, double offset_m) {
  const double r = p.norm();
  return r > 1e-9 ? Eigen::Vector2d(p * ((r + offset_m) / r)) : p;
}

Detection clusterDetection(const Cluster& c, double likelihood, double center_offset_m) {
  Detection d;
  d.position_m = movedAlongRay(c.centroid, center_offset_m);
  d.covariance = c.covariance;
  d.width_m = c.width_m;
  d.npoints = c.npoints();
  d.likelihood = std::clamp(likelihood, 0.0, 1.0);
  return d;
}

Detection legPairDetection(const Cluster& a, const Cluster& b, const Eigen::Vector2d& centre_a,
                           const Eigen::Vector2d& centre_b, double likelihood) {
  Detection d;
  d.position_m = 0.5 * (centre_a + centre_b);
  const Eigen::Vector2d half = 0.5 * (centre_a - centre_b);
  d.covariance = 0.25 * (a.covariance + b.covariance) + half * half.transpose();
  d.width_m = std::max({(a.points.front() - b.points.back()).norm(), (b.points.front() - a.points.back()).norm(),
                        a.width_m, b.width_m});
  d.npoints = a.npoints() + b.npoints();
  d.likelihood = std::clamp(likelihood, 0.0, 1.0);
  return d;
}

}  // namespace laflector::detection
