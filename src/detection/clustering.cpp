#include "detection/clustering.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "common/error.h"

namespace laflector::detection {

void ClusterOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (!(split_base_m > 0)) fail("split_base_m must be > 0");
  if (!(split_beam_factor >= 0)) fail("split_beam_factor must be >= 0");
  if (max_gap_beams < 0 || max_gap_beams > 16) fail("max_gap_beams must be in [0, 16]");
  if (min_points < 1) fail("min_points must be >= 1");
  if (!(min_width_m >= 0 && min_width_m <= 1)) fail("min_width_m must be in [0, 1]");
  if (!(sigma_floor_m > 0)) fail("sigma_floor_m must be > 0");
}

double splitDistance(const ClusterOptions& o, double range_m, double angle_increment_rad, int skipped) {
  return o.split_base_m + o.split_beam_factor * range_m * std::abs(angle_increment_rad) * (1 + skipped);
}

void computeClusterStats(Cluster& c, double sigma_floor_m) {
  const std::size_t n = c.points.size();
  if (n == 0) return;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : c.points) mean += p;
  mean /= static_cast<double>(n);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : c.points) cov += (p - mean) * (p - mean).transpose();
  if (n > 1) cov /= static_cast<double>(n - 1);
  c.centroid = mean;
  c.width_m = (c.points.back() - c.points.front()).norm();
  c.range_m = mean.norm();
  // Principal axes: extent along the major, depth along the minor.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d major = es.eigenvectors().col(1), minor = es.eigenvectors().col(0);
  double lo1 = 1e30, hi1 = -1e30, lo0 = 1e30, hi0 = -1e30;
  for (const auto& p : c.points) {
    const double a = (p - mean).dot(major), b = (p - mean).dot(minor);
    lo1 = std::min(lo1, a), hi1 = std::max(hi1, a), lo0 = std::min(lo0, b), hi0 = std::max(hi0, b);
  }
  c.extent_m = hi1 - lo1;
  c.depth_m = hi0 - lo0;
  c.covariance = cov / static_cast<double>(std::max<std::size_t>(n, 1)) +
                 Eigen::Matrix2d::Identity() * sigma_floor_m * sigma_floor_m;
}

void clusterPoints(const sensors::Scan& scan, const std::vector<int>& beams, const std::vector<Eigen::Vector2d>& points,
                   const ClusterOptions& o, std::vector<Cluster>& out, std::vector<Cluster>& spare) {
  for (Cluster& c : out) spare.push_back(std::move(c));
  out.clear();
  auto fresh = [&]() {
    if (spare.empty()) return Cluster();
    Cluster c = std::move(spare.back());
    spare.pop_back();
    c.beams.clear();
    c.points.clear();
    return c;  // every other field is set by computeClusterStats
  };
  Cluster cur = fresh();
  int last = -1;  // beam of the last point in cur
  Eigen::Vector2d last_p(0, 0);
  double last_r = 0.0;
  const double dtheta = std::abs(static_cast<double>(scan.angle_increment_rad));
  auto enough = [&]() {
    const int n = static_cast<int>(cur.points.size());
    if (n < o.min_points) return false;
    if (o.min_width_m <= 0.0 || dtheta <= 0.0) return true;
    double r = 0.0;
    for (const int b : cur.beams) r += scan.ranges_m[static_cast<std::size_t>(b)];
    r /= n;
    return n >= static_cast<int>(o.min_width_m / (std::max(r, 0.05) * dtheta));
  };
  auto flush = [&]() {
    if (enough()) {
      computeClusterStats(cur, o.sigma_floor_m);
      out.push_back(std::move(cur));
      cur = fresh();
    } else {
      cur.beams.clear();
      cur.points.clear();
    }
  };
  const std::size_t n = std::min(beams.size(), points.size());
  for (std::size_t k = 0; k < n; ++k) {
    const int i = beams[k];
    const double r = scan.ranges_m[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& p = points[k];
    if (last >= 0) {
      const int skipped = i - last - 1;
      const double split = splitDistance(o, 0.5 * (r + last_r), scan.angle_increment_rad, skipped);
      if (skipped > o.max_gap_beams || (p - last_p).norm() > split) flush();
    }
    cur.beams.push_back(i);
    cur.points.push_back(p);
    last = i;
    last_p = p;
    last_r = r;
  }
  flush();
  spare.push_back(std::move(cur));
}

std::vector<Cluster> clusterScan(const sensors::Scan& scan, const std::vector<uint8_t>& moving,
                                 const ClusterOptions& o) {
  std::vector<int> beams;
  std::vector<Eigen::Vector2d> points;
  const std::size_t n = std::min(scan.size(), moving.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!moving[i] || !scan.isReturn(i)) continue;
    beams.push_back(static_cast<int>(i));
    points.push_back(scan.point(i));
  }
  std::vector<Cluster> out, spare;
  clusterPoints(scan, beams, points, o, out, spare);
  return out;
}

std::vector<Cluster> clusterAllReturns(const sensors::Scan& scan, const ClusterOptions& options) {
  std::vector<uint8_t> all(scan.size(), 0);
  for (std::size_t i = 0; i < scan.size(); ++i) all[i] = scan.isReturn(i);
  return clusterScan(scan, all, options);
}

}  // namespace laflector::detection
