#include "detection/person_detector.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "detection/leg_pairing.h"

namespace laflector::detection {

void HeuristicOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (!(torso_width_min_m > 0 && torso_width_max_m > torso_width_min_m)) fail("torso widths must be 0 < min < max");
  if (!(leg_width_min_m > 0 && leg_width_max_m > leg_width_min_m)) fail("leg widths must be 0 < min < max");
  if (!(legs_together_max_m > leg_width_max_m)) fail("legs_together_max_m must be > leg_width_max_m");
  if (!(leg_pair_max_m > 0)) fail("leg_pair_max_m must be > 0");
  if (!(single_leg_factor >= 0 && single_leg_factor <= 1)) fail("single_leg_factor must be in [0, 1]");
  if (!(count_ratio_min > 0 && count_ratio_max > count_ratio_min)) fail("count ratios must be 0 < min < max");
  if (!(width_softness >= 0)) fail("width_softness must be >= 0");
  if (!(min_likelihood >= 0 && min_likelihood <= 1)) fail("min_likelihood must be in [0, 1]");
}

HeuristicDetector::HeuristicDetector(HeuristicOptions options) : options_(options) {
  options_.validate("HeuristicOptions");
}

double HeuristicDetector::expectedPoints(double width_m, double range_m, double angle_increment_rad) {
  const double gap = std::max(1e-6, range_m * std::abs(angle_increment_rad));
  return width_m / gap + 1.0;
}

namespace {
/// 1 inside [lo, hi], falling linearly to 0 at lo*(1-soft) and hi*(1+soft).
double trapezoid(double v, double lo, double hi, double soft) {
  if (v >= lo && v <= hi) return 1.0;
  if (soft <= 0) return 0.0;
  if (v < lo) return std::max(0.0, 1.0 - (lo - v) / (lo * soft));
  return std::max(0.0, 1.0 - (v - hi) / (hi * soft));
}
}  // namespace

double HeuristicDetector::score(const Cluster& c, double dtheta, double wmin, double wmax) const {
  if (c.points.empty()) return 0.0;
  // Each point stands for one beam footprint: a cluster of n points covers
  // its first-to-last width plus one beam gap.
  const double gap = c.range_m * std::abs(dtheta);
  const double w = c.width_m + gap;
  const double width_score = trapezoid(w, wmin, wmax, options_.width_softness);
  const double ratio = c.npoints() / expectedPoints(c.width_m, c.range_m, dtheta);
  double count_score = 1.0;
  if (ratio < options_.count_ratio_min) {
    count_score = std::max(0.0, (ratio - 0.5 * options_.count_ratio_min) / (0.5 * options_.count_ratio_min));
  } else if (ratio > options_.count_ratio_max) {
    count_score = std::max(0.0, 1.0 - (ratio - options_.count_ratio_max) / options_.count_ratio_max);
  }
  return width_score * count_score;
}

double HeuristicDetector::torsoScore(const Cluster& c, double dtheta) const {
  return score(c, dtheta, options_.torso_width_min_m, options_.torso_width_max_m);
}
double HeuristicDetector::legScore(const Cluster& c, double dtheta) const {
  return score(c, dtheta, options_.leg_width_min_m, options_.leg_width_max_m);
}
double HeuristicDetector::legsTogetherScore(const Cluster& c, double dtheta) const {
  // Wider than one leg, up to both legs side by side; a hard floor at the
  // leg maximum so that one cluster is not both a leg and a pair.
  const double w = c.width_m + c.range_m * std::abs(dtheta);
  if (w <= options_.leg_width_max_m) return 0.0;
  return score(c, dtheta, options_.leg_width_max_m, options_.legs_together_max_m);
}

std::vector<Detection> HeuristicDetector::detect(const std::vector<Cluster>& clusters, const DetectorContext& ctx) {
  std::vector<Detection> out;
  const double dtheta = ctx.scan ? ctx.scan->angle_increment_rad : 0.0;
  if (ctx.mount == site::MountHeight::kTorso) {
    for (const Cluster& c : clusters) {
      const double l = torsoScore(c, dtheta);
      if (l >= options_.min_likelihood) out.push_back(clusterDetection(c, l, options_.torso_center_offset_m));
    }
    return out;
  }
  // Leg height: legs first, then greedy pairing of the closest legs.
  struct Leg {
    std::size_t cluster;
    double score;
    Eigen::Vector2d centre;
  };
  std::vector<Leg> legs;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    const Cluster& c = clusters[k];
    const double together = legsTogetherScore(c, dtheta);
    if (together >= options_.min_likelihood) {
      out.push_back(clusterDetection(c, together, options_.leg_center_offset_m + 0.5 * options_.leg_width_min_m));
      continue;
    }
    const double l = legScore(c, dtheta);
    if (l >= options_.min_likelihood) {
      legs.push_back({k, l, movedAlongRay(c.centroid, options_.leg_center_offset_m)});
    }
  }
  std::vector<Eigen::Vector2d> centres;
  for (const Leg& leg : legs) centres.push_back(leg.centre);
  std::vector<bool> used;
  for (const auto& [a, b] : pairClosest(centres, options_.leg_pair_max_m, used)) {
    out.push_back(legPairDetection(clusters[legs[a].cluster], clusters[legs[b].cluster], legs[a].centre, legs[b].centre,
                                   0.5 * (legs[a].score + legs[b].score)));
  }
  for (std::size_t k = 0; k < legs.size(); ++k) {
    if (used[k]) continue;
    const double l = legs[k].score * options_.single_leg_factor;
    if (l < options_.min_likelihood) continue;
    Detection d = clusterDetection(clusters[legs[k].cluster], l, options_.leg_center_offset_m);
    // One leg: the person's centre is within a leg spacing of it.
    d.covariance += Eigen::Matrix2d::Identity() * 0.15 * 0.15;
    out.push_back(d);
  }
  return out;
}

}  // namespace laflector::detection
