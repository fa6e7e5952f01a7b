#include "calibration/people.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace laflector::calibration {

using geometry::Pose2;

std::vector<Tracklet> buildTracklets(const std::vector<std::vector<MovingCluster>>& per_scan,
                                     const PeopleOptions& o) {
  std::vector<Tracklet> done, active;
  const int64_t max_gap_ns = static_cast<int64_t>(o.max_link_gap_s * 1e9);
  for (const auto& clusters : per_scan) {
    if (clusters.empty()) continue;
    const int64_t t = clusters.front().stamp_ns;
    // Close tracklets unseen for too long.
    for (std::size_t k = 0; k < active.size();) {
      if (t - active[k].stamp_ns.back() > max_gap_ns) {
        done.push_back(std::move(active[k]));
        active.erase(active.begin() + static_cast<long>(k));
      } else {
        ++k;
      }
    }
    // Greedy nearest-first assignment of clusters to active tracklets.
    struct Cand {
      double d;
      std::size_t track, cluster;
    };
    std::vector<Cand> cands;
    for (std::size_t k = 0; k < active.size(); ++k) {
      for (std::size_t c = 0; c < clusters.size(); ++c) {
        const double d = (active[k].position_m.back() - clusters[c].position_m).norm();
        if (d < o.link_distance_m) cands.push_back({d, k, c});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.d < b.d; });
    std::vector<bool> track_used(active.size(), false), cl_used(clusters.size(), false);
    for (const auto& c : cands) {
      if (track_used[c.track] || cl_used[c.cluster]) continue;
      track_used[c.track] = cl_used[c.cluster] = true;
      active[c.track].stamp_ns.push_back(t);
      active[c.track].position_m.push_back(clusters[c.cluster].position_m);
      active[c.track].legs.push_back(clusters[c.cluster].legs);
    }
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (cl_used[c]) continue;
      Tracklet tr;
      tr.stamp_ns.push_back(t);
      tr.position_m.push_back(clusters[c].position_m);
      tr.legs.push_back(clusters[c].legs);
      active.push_back(std::move(tr));
    }
  }
  for (auto& a : active) done.push_back(std::move(a));
  std::vector<Tracklet> out;
  for (auto& d : done) {
    if (static_cast<int>(d.stamp_ns.size()) >= o.min_track_samples) out.push_back(std::move(d));
  }
  return out;
}

std::vector<CentroidPair> timeAlignedPairs(const std::vector<Tracklet>& ti, const std::vector<Tracklet>& tj,
                                           const PeopleOptions& o, int min_legs_i, int min_legs_j) {
  auto legsOk = [](const Tracklet& tr, std::size_t k, int min_legs) {
    return min_legs <= 1 || (k < tr.legs.size() && tr.legs[k] >= min_legs);
  };
  std::vector<CentroidPair> out;
  const int64_t max_dt = static_cast<int64_t>(o.max_pair_dt_s * 1e9);
  for (std::size_t a = 0; a < ti.size(); ++a) {
    const Tracklet& A = ti[a];
    for (std::size_t b = 0; b < tj.size(); ++b) {
      const Tracklet& B = tj[b];
      if (A.stamp_ns.back() < B.stamp_ns.front() || B.stamp_ns.back() < A.stamp_ns.front()) continue;
      for (std::size_t k = 0; k < A.stamp_ns.size(); ++k) {
        if (!legsOk(A, k, min_legs_i)) continue;
        const int64_t t = A.stamp_ns[k];
        const auto it = std::lower_bound(B.stamp_ns.begin(), B.stamp_ns.end(), t);
        const std::size_t hi = static_cast<std::size_t>(it - B.stamp_ns.begin());
        Eigen::Vector2d p;
        if (hi < B.stamp_ns.size() && B.stamp_ns[hi] == t) {
          if (!legsOk(B, hi, min_legs_j)) continue;
          p = B.position_m[hi];
        } else {
          if (hi == 0 || hi >= B.stamp_ns.size()) continue;
          if (!legsOk(B, hi - 1, min_legs_j) || !legsOk(B, hi, min_legs_j)) continue;
          const int64_t t0 = B.stamp_ns[hi - 1], t1 = B.stamp_ns[hi];
          if (t - t0 > max_dt || t1 - t > max_dt) continue;
          const double f = static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
          p = (1 - f) * B.position_m[hi - 1] + f * B.position_m[hi];
        }
        out.push_back({A.position_m[k], p, t, static_cast<int>(a), static_cast<int>(b)});
      }
    }
  }
  return out;
}

double twoLegShare(const std::vector<Tracklet>& tracks) {
  std::size_t n = 0, two = 0;
  for (const auto& tr : tracks) {
    n += tr.legs.size();
    for (int l : tr.legs) two += l >= 2;
  }
  return n ? static_cast<double>(two) / static_cast<double>(n) : 0.0;
}

Pose2 rigidFit(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || a.size() != b.size()) return Pose2();
  Eigen::Vector2d ma(0, 0), mb(0, 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    ma += a[k];
    mb += b[k];
  }
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  double sxx = 0, sxy = 0;  // sum of dot and cross of centred pairs
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Eigen::Vector2d pa = a[k] - ma, pb = b[k] - mb;
    sxx += pb.dot(pa);
    sxy += pb.x() * pa.y() - pb.y() * pa.x();
  }
  const double yaw = std::atan2(sxy, sxx);
  const Pose2 R(0, 0, yaw);
  const Eigen::Vector2d t = ma - R * mb;
  return Pose2(t.x(), t.y(), yaw);
}

PeopleMatch matchPeople(const std::vector<CentroidPair>& pairs, const PeopleOptions& o) {
  PeopleMatch out;
  out.candidates = static_cast<int>(pairs.size());
  std::map<std::pair<int, int>, std::vector<int>> groups;
  for (std::size_t k = 0; k < pairs.size(); ++k) groups[{pairs[k].track_i, pairs[k].track_j}].push_back(static_cast<int>(k));

  auto inliersOf = [&](const Pose2& T, std::vector<int>* idx) {
    int n = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if ((pairs[k].a_i - T * pairs[k].b_j).norm() < o.inlier_distance_m) {
        ++n;
        if (idx) idx->push_back(static_cast<int>(k));
      }
    }
    return n;
  };
  std::vector<std::pair<int, Pose2>> hyps;
  for (const auto& [key, idx] : groups) {
    if (static_cast<int>(idx.size()) < o.min_track_samples) continue;
    std::vector<Eigen::Vector2d> a, b;
    Eigen::Vector2d lo = pairs[idx[0]].a_i, hi = lo;
    for (int k : idx) {
      a.push_back(pairs[k].a_i);
      b.push_back(pairs[k].b_j);
      lo = lo.cwiseMin(pairs[k].a_i);
      hi = hi.cwiseMax(pairs[k].a_i);
    }
    if ((hi - lo).norm() < o.min_track_extent_m) continue;
    const Pose2 T = rigidFit(a, b);
    hyps.emplace_back(inliersOf(T, nullptr), T);
  }
  if (hyps.empty()) return out;
  std::sort(hyps.begin(), hyps.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  Pose2 T = hyps.front().second;
  // Refit on the inliers (a few rounds, since the inlier set moves with T).
  std::vector<int> idx;
  for (int round = 0; round < 4; ++round) {
    idx.clear();
    inliersOf(T, &idx);
    if (idx.size() < 3) break;
    std::vector<Eigen::Vector2d> a, b;
    for (int k : idx) {
      a.push_back(pairs[k].a_i);
      b.push_back(pairs[k].b_j);
    }
    T = rigidFit(a, b);
  }
  idx.clear();
  out.inliers = inliersOf(T, &idx);
  out.inlier_index = idx;
  out.T_i_j = T;
  double ss = 0.0;
  for (int k : idx) ss += (pairs[k].a_i - T * pairs[k].b_j).squaredNorm();
  out.rms_m = idx.empty() ? 0.0 : std::sqrt(ss / idx.size());
  out.valid = out.inliers >= o.min_inliers;
  for (std::size_t h = 1; h < hyps.size(); ++h) {
    const Pose2& H = hyps[h].second;
    const bool distinct = std::hypot(H.x - T.x, H.y - T.y) > 0.5 || std::abs(geometry::wrapAngle(H.yaw - T.yaw)) > 0.2;
    if (distinct) {
      out.ambiguous = hyps[h].first > o.ambiguity_ratio * out.inliers;
      break;
    }
  }
  return out;
}

PeopleSamples peopleSamples(const std::vector<Tracklet>& tracks, double window_s) {
  struct Row {
    int64_t t;
    Eigen::Vector2d p, v;
    int track;
  };
  std::vector<Row> rows;
  const int64_t half = static_cast<int64_t>(0.5 * window_s * 1e9);
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Tracklet& tr = tracks[k];
    const std::size_t n = tr.stamp_ns.size();
    std::size_t lo = 0, hi = 0;  // the window [lo, hi) around sample i
    for (std::size_t i = 0; i < n; ++i) {
      // The motion over the window, not from one scan to the next: the
      // centroid of two legs jumps as they swing and hide each other (most
      // when a person walks towards the sensor), the walk is smooth. A
      // least-squares line p(t) = p_i + v (t - t_i) over the window gives
      // the sample's position and velocity.
      while (lo < i && tr.stamp_ns[i] - tr.stamp_ns[lo] > half) ++lo;
      if (hi < i + 1) hi = i + 1;
      while (hi < n && tr.stamp_ns[hi] - tr.stamp_ns[i] <= half) ++hi;
      double st = 0, stt = 0, w = 0;
      Eigen::Vector2d sp(0, 0), stp(0, 0);
      for (std::size_t m = lo; m < hi; ++m) {
        const double t = static_cast<double>(tr.stamp_ns[m] - tr.stamp_ns[i]) * 1e-9;
        st += t;
        stt += t * t;
        sp += tr.position_m[m];
        stp += t * tr.position_m[m];
        w += 1.0;
      }
      const double det = w * stt - st * st;
      Eigen::Vector2d p = tr.position_m[i], v(0, 0);
      if (hi - lo >= 3 && det > 1e-12) {
        v = (w * stp - st * sp) / det;
        p = (sp - v * st) / w;
      }
      rows.push_back({tr.stamp_ns[i], p, v, static_cast<int>(k)});
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  PeopleSamples out;
  std::vector<double> ranges;
  for (const auto& r : rows) {
    out.stamp_ns.push_back(r.t);
    out.position_m.push_back(r.p);
    out.velocity_mps.push_back(r.v);
    out.track.push_back(r.track);
    ranges.push_back(r.p.norm());
  }
  if (!ranges.empty()) {
    const std::size_t k = ranges.size() * 9 / 10;
    std::nth_element(ranges.begin(), ranges.begin() + static_cast<long>(k), ranges.end());
    out.detect_range_m = ranges[k];
  }
  return out;
}

namespace {

// One way: a's samples (subsampled) tested in b's view.
void evidenceOneWay(const PeopleSamples& a, const StaticEnvironment& env_b, const PeopleSamples& b,
                    const Pose2& T_b_a, const PeopleOptions& o, PeopleEvidence& ev,
                    std::map<std::pair<int, int>, int>& agreeing) {
  if (a.size() == 0 || env_b.beams() == 0) return;
  const int64_t dt = static_cast<int64_t>(o.evidence_dt_s * 1e9);
  const double step = std::max(1.0, static_cast<double>(a.size()) / std::max(1, o.evidence_max_samples));
  const double range = std::min(o.moving.max_range_m - 0.5, b.detect_range_m);
  for (double f = 0.0; f < static_cast<double>(a.size()); f += step) {
    const std::size_t k = static_cast<std::size_t>(f);
    const Eigen::Vector2d q = T_b_a * a.position_m[k];
    const double d = q.norm();
    if (d < 0.3 || d > range) continue;
    // Open floor up to its wall, or out to its range where it sees nothing.
    const double r = env_b.freeRangeAt(std::atan2(q.y(), q.x()));
    if (!std::isfinite(r) || d > r - o.evidence_free_margin_m) continue;
    ++ev.expected;
    const Eigen::Vector2d v = T_b_a.rotation() * a.velocity_mps[k];
    const int64_t t = a.stamp_ns[k];
    auto it = std::lower_bound(b.stamp_ns.begin(), b.stamp_ns.end(), t - dt);
    for (std::size_t i = static_cast<std::size_t>(it - b.stamp_ns.begin()); i < b.size() && b.stamp_ns[i] <= t + dt;
         ++i) {
      if ((b.position_m[i] - q).norm() < o.evidence_distance_m &&
          (b.velocity_mps[i] - v).norm() < o.evidence_speed_mps) {
        ++ev.agree;
        ++agreeing[{a.track[k], b.track[i]}];
        break;
      }
    }
  }
}

}  // namespace

PeopleEvidence peopleEvidence(const StaticEnvironment& env_a, const PeopleSamples& a, const Pose2& T_site_a,
                              const StaticEnvironment& env_b, const PeopleSamples& b, const Pose2& T_site_b,
                              const PeopleOptions& o) {
  PeopleEvidence ev;
  const Pose2 T_b_a = T_site_b.inverse() * T_site_a;
  std::map<std::pair<int, int>, int> ab, ba;
  evidenceOneWay(a, env_b, b, T_b_a, o, ev, ab);
  evidenceOneWay(b, env_a, a, T_b_a.inverse(), o, ev, ba);
  // A person seen by both: a tracklet pair agreeing either way.
  std::set<std::pair<int, int>> shared;
  for (const auto& [k, n] : ab) {
    if (n >= o.shared_person_samples) shared.insert(k);
  }
  for (const auto& [k, n] : ba) {
    if (n >= o.shared_person_samples) shared.insert({k.second, k.first});
  }
  ev.shared_people = static_cast<int>(shared.size());
  return ev;
}

}  // namespace laflector::calibration
