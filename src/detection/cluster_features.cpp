#include "detection/cluster_features.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace laflector::detection {

const std::vector<std::string>& clusterFeatureNames() {
  static const std::vector<std::string> kNames = {
      "num_points",   "width_m",       "length_m",        "depth_m",          "std_dev_m",
      "mean_median_dev_m", "jump_prev_m", "jump_next_m",  "range_step_prev_m", "range_step_next_m",
      "linearity_m2", "circularity_m2", "radius_m",       "boundary_length_m", "boundary_regularity_m",
      "mean_curvature", "mean_angle_diff_rad", "iav_mean_rad", "iav_std_rad", "range_m",
      "count_ratio"};
  return kNames;
}

namespace {

constexpr double kMaxRadiusM = 10.0;

/// Neighbour return outside the cluster on one side: beam `from` stepping by
/// `step`, skipping up to two no-returns. -1 when none.
int neighbourBeam(const sensors::Scan& scan, int from, int step) {
  for (int k = 0, i = from; k < 3 && i >= 0 && i < static_cast<int>(scan.size()); ++k, i += step)
    if (scan.isReturn(static_cast<std::size_t>(i))) return i;
  return -1;
}

double median(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<long>(m)));
}

}  // namespace

ClusterFeatures computeClusterFeatures(const Cluster& c, const sensors::Scan& scan) {
  ClusterFeatures f{};
  const std::size_t n = c.points.size();
  if (n == 0) return f;
  const auto& P = c.points;
  const Eigen::Vector2d& mean = c.centroid;  // cluster stats (computeClusterStats) come first, as extent and depth
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : P) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(n);

  f[kFeatNumPoints] = static_cast<float>(n);
  f[kFeatWidth] = static_cast<float>(c.width_m);
  f[kFeatLength] = static_cast<float>(c.extent_m);
  f[kFeatDepth] = static_cast<float>(c.depth_m);
  f[kFeatStdDev] = static_cast<float>(std::sqrt(cov.trace()));
  {
    std::vector<double> xs, ys;
    for (const auto& p : P) xs.push_back(p.x()), ys.push_back(p.y());
    const Eigen::Vector2d med(median(xs), median(ys));
    double s = 0.0;
    for (const auto& p : P) s += (p - med).norm();
    f[kFeatMeanMedianDev] = static_cast<float>(s / static_cast<double>(n));
  }
  // Neighbours in the scan.
  const int first = c.beams.empty() ? -1 : c.beams.front(), last = c.beams.empty() ? -1 : c.beams.back();
  auto side = [&](int beam, int step, const Eigen::Vector2d& edge, int jump_idx, int step_idx) {
    const int nb = beam < 0 ? -1 : neighbourBeam(scan, beam + step, step);
    if (nb < 0) {
      f[jump_idx] = kFeatureNoNeighbourM;
      f[step_idx] = kFeatureNoNeighbourM;
      return;
    }
    const Eigen::Vector2d q = scan.point(static_cast<std::size_t>(nb));
    const double cap = kFeatureNoNeighbourM;
    f[jump_idx] = static_cast<float>(std::min((q - edge).norm(), cap));
    f[step_idx] = static_cast<float>(std::clamp(q.norm() - edge.norm(), -cap, cap));
  };
  side(first, -1, P.front(), kFeatJumpPrev, kFeatRangeStepPrev);
  side(last, +1, P.back(), kFeatJumpNext, kFeatRangeStepNext);

  // Line: smallest eigenvalue of the (population) covariance.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  f[kFeatLinearity] = static_cast<float>(std::max(0.0, es.eigenvalues()(0)));

  // Circle (Kasa algebraic fit): x^2 + y^2 + D x + E y + F = 0, centred on the
  // mean for conditioning.
  double radius = 0.5 * f[kFeatWidth], circ = 0.0;
  if (n >= 3) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 3);
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d q = P[i] - mean;
      A.row(static_cast<Eigen::Index>(i)) << q.x(), q.y(), 1.0;
      b(static_cast<Eigen::Index>(i)) = -(q.x() * q.x() + q.y() * q.y());
    }
    const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
    const Eigen::Vector2d centre(-0.5 * s(0), -0.5 * s(1));
    const double r2 = centre.squaredNorm() - s(2);
    if (std::isfinite(r2) && r2 > 0 && std::sqrt(r2) < kMaxRadiusM) {
      radius = std::sqrt(r2);
      for (const auto& p : P) {
        const double e = (p - mean - centre).norm() - radius;
        circ += e * e;
      }
      circ /= static_cast<double>(n);
    } else {
      radius = kMaxRadiusM;
      circ = f[kFeatLinearity];  // a straight line: its residual
    }
  }
  f[kFeatRadius] = static_cast<float>(radius);
  f[kFeatCircularity] = static_cast<float>(circ);

  // Boundary.
  double len = 0.0, len2 = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = (P[i] - P[i - 1]).norm();
    len += d;
    len2 += d * d;
  }
  f[kFeatBoundaryLength] = static_cast<float>(len);
  if (n >= 2) {
    const double m = len / static_cast<double>(n - 1);
    f[kFeatBoundaryRegularity] = static_cast<float>(std::sqrt(std::max(0.0, len2 / static_cast<double>(n - 1) - m * m)));
  }
  // Curvature and turning angles of consecutive triples.
  double curv = 0.0, turn = 0.0;
  int triples = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = P[i - 1], b = P[i], cpt = P[i + 1];
    const double ab = (b - a).norm(), bc = (cpt - b).norm(), ca = (a - cpt).norm();
    const double area2 = std::abs((b - a).x() * (cpt - a).y() - (b - a).y() * (cpt - a).x());  // 2 * area
    if (ab > 1e-9 && bc > 1e-9 && ca > 1e-9) {
      curv += 2.0 * area2 / (ab * bc * ca);
      const Eigen::Vector2d u = (b - a) / ab, v = (cpt - b) / bc;
      turn += std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v)));
    }
    ++triples;
  }
  if (triples > 0) {
    f[kFeatMeanCurvature] = static_cast<float>(curv / triples);
    f[kFeatMeanAngleDiff] = static_cast<float>(turn / triples);
  }
  // Inscribed angles (first, p, last) at the interior points.
  if (n >= 3) {
    double s = 0.0, s2 = 0.0;
    int k = 0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Eigen::Vector2d u = P.front() - P[i], v = P.back() - P[i];
      if (u.norm() < 1e-9 || v.norm() < 1e-9) continue;
      const double ang = std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
      s += ang;
      s2 += ang * ang;
      ++k;
    }
    if (k > 0) {
      const double m = s / k;
      f[kFeatIavMean] = static_cast<float>(m);
      f[kFeatIavStd] = static_cast<float>(std::sqrt(std::max(0.0, s2 / k - m * m)));
    }
  } else {
    f[kFeatIavMean] = static_cast<float>(M_PI);
  }
  f[kFeatRange] = static_cast<float>(c.range_m);
  const double gap = std::max(1e-6, c.range_m * std::abs(static_cast<double>(scan.angle_increment_rad)));
  f[kFeatCountRatio] = static_cast<float>(static_cast<double>(n) / (c.width_m / gap + 1.0));
  return f;
}

std::vector<ClusterFeatures> computeClusterFeatures(const std::vector<Cluster>& clusters, const sensors::Scan& scan) {
  std::vector<ClusterFeatures> out;
  out.reserve(clusters.size());
  for (const Cluster& c : clusters) out.push_back(computeClusterFeatures(c, scan));
  return out;
}

}  // namespace laflector::detection
