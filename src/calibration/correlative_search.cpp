#include "calibration/correlative_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

namespace laflector::calibration {
namespace {

using geometry::Pose2;

std::vector<Eigen::Vector2d> subsample(const std::vector<Eigen::Vector2d>& pts, double spacing) {
  std::vector<Eigen::Vector2d> out;
  std::unordered_set<int64_t> seen;
  for (const auto& p : pts) {
    const int64_t vx = static_cast<int64_t>(std::floor(p.x() / spacing));
    const int64_t vy = static_cast<int64_t>(std::floor(p.y() / spacing));
    if (seen.insert((vx << 32) ^ (vy & 0xffffffff)).second) out.push_back(p);
  }
  return out;
}

// Sum over `pts` (in frame b) of the match kernel against `field_a`, minus
// conflicts with a's free space, for T_a_b.
double oneWay(const StaticEnvironment& a, const LikelihoodField& field_a, const std::vector<Eigen::Vector2d>& pts,
              const Pose2& T_a_b, const CorrelativeSearchOptions& o) {
  const double inv2s2 = 1.0 / (2.0 * o.match_sigma_m * o.match_sigma_m);
  double s = 0.0;
  for (const auto& p : pts) {
    const Eigen::Vector2d q = T_a_b * p;
    const double d = field_a.distance(q);
    s += std::exp(-d * d * inv2s2);
    if (o.free_space_weight > 0) {
      const double r = a.staticRangeAt(std::atan2(q.y(), q.x()));
      if (std::isfinite(r) && q.norm() < r - o.free_space_margin_m) s -= o.free_space_weight;
    }
  }
  return s;
}

void countOneWay(const StaticEnvironment& a, const LikelihoodField& field_a, const std::vector<Eigen::Vector2d>& pts,
                 const Pose2& T_a_b, const CorrelativeSearchOptions& o, MatchCounts& c,
                 const std::vector<Eigen::Vector2d>* normals) {
  const double inv2s2 = 1.0 / (2.0 * o.match_sigma_m * o.match_sigma_m);
  const Eigen::Vector2d b_origin = T_a_b.translation();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d q = T_a_b * pts[i];
    const double d = field_a.distance(q);
    if (normals && d < 2.0 * o.match_sigma_m) {
      // Both sensors see this surface: from the same side of it?
      const Eigen::Vector2d n = T_a_b.rotation() * (*normals)[i];
      const double sa = n.dot(-q), sb = n.dot(b_origin - q);
      if (n.squaredNorm() > 0.5 && sa * sb < 0 && std::abs(sa) > 0.05 * q.norm() &&
          std::abs(sb) > 0.05 * (b_origin - q).norm()) {
        ++c.conflicts;
        continue;
      }
    }
    c.matched += std::exp(-d * d * inv2s2);
    // In front of a's surface at that bearing, on the nearest beam and both
    // its neighbours, and away from every surface of a (a beam grazing a
    // wall changes range fast with bearing: the nearest beam's range alone
    // would call points on that wall conflicts).
    if (d <= o.free_space_margin_m) continue;
    const int k = a.beamAt(std::atan2(q.y(), q.x()));
    if (k < 0) continue;
    double r = std::numeric_limits<double>::infinity();
    for (int b = std::max(0, k - 1); b <= std::min(static_cast<int>(a.beams()) - 1, k + 1); ++b) {
      const float rb = a.static_range_m[static_cast<std::size_t>(b)];
      if (std::isfinite(rb)) r = std::min(r, static_cast<double>(rb));
    }
    if (std::isfinite(r) && q.norm() < r - o.free_space_margin_m) ++c.conflicts;
  }
}

struct Scorer {
  const StaticEnvironment& ref;
  const LikelihoodField& ref_field;
  const StaticEnvironment& src;
  const LikelihoodField& src_field;
  std::vector<Eigen::Vector2d> ref_pts, src_pts;
  const CorrelativeSearchOptions& o;
  double operator()(const Pose2& T) const {
    const double n = static_cast<double>(ref_pts.size() + src_pts.size());
    if (n == 0) return 0.0;
    return (oneWay(ref, ref_field, src_pts, T, o) + oneWay(src, src_field, ref_pts, T.inverse(), o)) / n;
  }
};

bool sameCandidate(const Pose2& a, const Pose2& b, const CorrelativeSearchOptions& o) {
  return std::hypot(a.x - b.x, a.y - b.y) < o.distinct_m &&
         std::abs(geometry::wrapAngle(a.yaw - b.yaw)) < geometry::degToRad(o.distinct_deg);
}

Pose2 climb(const Scorer& score, Pose2 T, double& best) {
  double step_xy = 0.1, step_yaw = geometry::degToRad(1.0);
  best = score(T);
  while (step_xy > 0.004) {
    bool moved = false;
    const Pose2 moves[6] = {{step_xy, 0, 0}, {-step_xy, 0, 0}, {0, step_xy, 0},
                            {0, -step_xy, 0}, {0, 0, step_yaw}, {0, 0, -step_yaw}};
    Pose2 best_T = T;
    for (const auto& m : moves) {
      const Pose2 c(T.x + m.x, T.y + m.y, T.yaw + m.yaw);
      const double s = score(c);
      if (s > best + 1e-9) {
        best = s;
        best_T = c;
        moved = true;
      }
    }
    T = best_T;
    if (!moved) {
      step_xy *= 0.5;
      step_yaw *= 0.5;
    }
  }
  return T;
}

}  // namespace

std::vector<Eigen::Vector2d> subsamplePoints(const std::vector<Eigen::Vector2d>& points, double spacing_m) {
  return subsample(points, spacing_m);
}

double matchScore(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                  const std::vector<Eigen::Vector2d>& ref_points, const StaticEnvironment& src,
                  const LikelihoodField& src_field, const std::vector<Eigen::Vector2d>& src_points,
                  const Pose2& T, const CorrelativeSearchOptions& o) {
  Scorer s{ref, ref_field, src, src_field, ref_points, src_points, o};
  return s(T);
}

MatchCounts matchCounts(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                        const std::vector<Eigen::Vector2d>& ref_points, const StaticEnvironment& src,
                        const LikelihoodField& src_field, const std::vector<Eigen::Vector2d>& src_points,
                        const Pose2& T, const CorrelativeSearchOptions& o,
                        const std::vector<Eigen::Vector2d>* ref_normals,
                        const std::vector<Eigen::Vector2d>* src_normals) {
  MatchCounts c;
  countOneWay(ref, ref_field, src_points, T, o, c, src_normals);
  countOneWay(src, src_field, ref_points, T.inverse(), o, c, ref_normals);
  return c;
}

double matchScore(const StaticEnvironment& ref, const LikelihoodField& ref_field, const StaticEnvironment& src,
                  const LikelihoodField& src_field, const Pose2& T, const CorrelativeSearchOptions& o) {
  Scorer s{ref, ref_field, src, src_field, subsample(ref.points, o.coarse_point_spacing_m),
           subsample(src.points, o.coarse_point_spacing_m), o};
  return s(T);
}

double overlapFraction(const StaticEnvironment& ref, const LikelihoodField& ref_field, const StaticEnvironment& src,
                       const LikelihoodField& src_field, const Pose2& T, double distance_m) {
  std::size_t hit = 0;
  const std::size_t n = ref.points.size() + src.points.size();
  for (const auto& p : src.points) hit += ref_field.distance(T * p) < distance_m;
  const Pose2 Ti = T.inverse();
  for (const auto& p : ref.points) hit += src_field.distance(Ti * p) < distance_m;
  return n ? static_cast<double>(hit) / n : 0.0;
}

PairMatch correlativeSearch(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                            const StaticEnvironment& src, const LikelihoodField& src_field,
                            const CorrelativeSearchOptions& o) {
  PairMatch out;
  Scorer score{ref, ref_field, src, src_field, subsample(ref.points, o.coarse_point_spacing_m),
               subsample(src.points, o.coarse_point_spacing_m), o};
  const auto& rp = score.ref_pts;
  const auto& sp = score.src_pts;
  if (rp.empty() || sp.empty()) return out;

  // Coarse level: for each yaw, every (ref, src) point pair votes for the
  // translation that would make them coincide; the vote grid is the
  // correlation of the two point images, so its peak is the best translation.
  double max_r = 0.0;
  for (const auto& p : sp) max_r = std::max(max_r, p.norm());
  Eigen::Vector2d lo = rp.front(), hi = rp.front();
  for (const auto& q : rp) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo -= Eigen::Vector2d::Constant(max_r + 1.0);
  hi += Eigen::Vector2d::Constant(max_r + 1.0);
  const double res = o.coarse_resolution_m;
  const int W = static_cast<int>(std::ceil((hi.x() - lo.x()) / res)) + 2;
  const int H = static_cast<int>(std::ceil((hi.y() - lo.y()) / res)) + 2;
  std::vector<uint32_t> votes(static_cast<std::size_t>(W) * H);
  struct Coarse {
    double votes;
    Pose2 T;
  };
  std::vector<Coarse> coarse;
  const int nyaw = static_cast<int>(std::round(360.0 / o.yaw_step_deg));
  std::vector<Eigen::Vector2d> rot(sp.size());
  for (int k = 0; k < nyaw; ++k) {
    const double yaw = geometry::degToRad(k * o.yaw_step_deg);
    const Pose2 R(0, 0, yaw);
    for (std::size_t i = 0; i < sp.size(); ++i) rot[i] = R * sp[i];
    std::fill(votes.begin(), votes.end(), 0u);
    for (const auto& q : rp) {
      for (const auto& r : rot) {
        const int c = static_cast<int>((q.x() - r.x() - lo.x()) / res);
        const int w = static_cast<int>((q.y() - r.y() - lo.y()) / res);
        if (c >= 0 && w >= 0 && c < W && w < H) ++votes[static_cast<std::size_t>(w) * W + c];
      }
    }
    // Peak of the 2x2 box sum (half a bin of tolerance either way).
    uint32_t best = 0;
    int bc = 0, bw = 0;
    for (int w = 0; w + 1 < H; ++w) {
      const uint32_t* r0 = &votes[static_cast<std::size_t>(w) * W];
      const uint32_t* r1 = r0 + W;
      for (int c = 0; c + 1 < W; ++c) {
        const uint32_t v = r0[c] + r0[c + 1] + r1[c] + r1[c + 1];
        if (v > best) {
          best = v;
          bc = c;
          bw = w;
        }
      }
    }
    coarse.push_back({static_cast<double>(best), Pose2(lo.x() + (bc + 1) * res, lo.y() + (bw + 1) * res, yaw)});
  }
  std::sort(coarse.begin(), coarse.end(), [](const Coarse& a, const Coarse& b) { return a.votes > b.votes; });

  // Fine level: hill-climb the distinct best coarse peaks on the full score.
  std::vector<Pose2> seeds;
  for (const auto& c : coarse) {
    if (static_cast<int>(seeds.size()) >= o.candidates) break;
    bool dup = false;
    for (const auto& s : seeds) dup = dup || sameCandidate(s, c.T, o);
    if (!dup) seeds.push_back(c.T);
  }
  std::vector<std::pair<Pose2, double>> refined;
  for (const auto& s : seeds) {
    double sc = 0.0;
    const Pose2 T = climb(score, s, sc);
    refined.emplace_back(T, sc);
  }
  std::sort(refined.begin(), refined.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& r : refined) {
    bool dup = false;
    for (const auto& k : out.ranked) dup = dup || sameCandidate(k.first, r.first, o);
    if (!dup) out.ranked.push_back(r);
  }
  out.T_ref_src = out.ranked.front().first;
  out.score = out.ranked.front().second;
  if (out.ranked.size() > 1) {
    out.second = out.ranked[1].first;
    out.second_score = out.ranked[1].second;
  }
  out.ambiguous = out.score <= 0.0 || out.second_score > o.ambiguity_ratio * out.score;
  out.match_fraction = overlapFraction(ref, ref_field, src, src_field, out.T_ref_src, 0.1);
  return out;
}

}  // namespace laflector::calibration
