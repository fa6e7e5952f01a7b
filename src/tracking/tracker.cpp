#include "tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "tracking/hungarian.h"

namespace laflector::tracking {

const char* trackStateName(TrackState s) {
  switch (s) {
    case TrackState::kTentative: return "tentative";
    case TrackState::kConfirmed: return "confirmed";
    case TrackState::kCoasting: return "coasting";
    case TrackState::kDeleted: return "deleted";
    case TrackState::kOccluded: return "occluded";
  }
  return "?";
}

namespace {

constexpr int kMaxSensors = 64;
constexpr int64_t kRecentNs = 1000000000;  // "sensors that saw it recently": 1 s

double seconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

struct Track {
  int64_t id = 0;
  TrackState state = TrackState::kTentative;
  std::unique_ptr<TrackFilter> filter;
  int64_t born_ns = 0;
  int64_t last_seen_ns = 0;
  int hits = 0;
  int64_t first_free_miss_ns = -1;  // first "in clear view and absent" since last seen
  int64_t last_occupied_ns = -1;    // last time a beam ended on it while it stood
  int64_t dup_since_ns = -1;        // start of the current near-duplicate episode
  bool held = false;
  // Per sensor (bit s), its latest scan said the track is occluded: each
  // scan re-judges its own bit (a sensor that no longer sees anything in
  // front, or no longer has it in view, stops hiding it). Hidden while any
  // bit is set and no sensor sees the place free.
  uint64_t hidden_from = 0;
  double seen_speed_mps = 0.0;      // speed after the last hit
  Eigen::Vector2d birth_m{0, 0};    // where it was born
  double travel_m = 0.0;            // farthest it has been from there
  bool on_clutter = false;          // born on static clutter (or never-seen-free space): must move to be confirmed
  bool by_shape = false;            // fed by a person-by-shape detection (Measurement::by_shape)
  int static_hits = 0;              // consecutive hits on static structure (evidence grid)
  std::vector<int64_t> seen_by_ns;  // per sensor, last time it saw this track
  bool recallable = false;          // deleted unseen: its identity may be taken back (recall_window_s)

  bool established() const {
    return state == TrackState::kConfirmed || state == TrackState::kCoasting || state == TrackState::kOccluded;
  }
};

/// Track indices sorted by x: the tracks within d of x in x, without looking
/// at every track (the pairwise rules are local; all pairs cost O(n^2) per
/// update with 200 people).
class ByX {
 public:
  void clear() { v_.clear(); }
  void add(double x, int index) { v_.emplace_back(x, index); }
  void sort() { std::sort(v_.begin(), v_.end()); }
  /// fn(index) for every entry with |x_entry - x| < d (and a few at exactly
  /// d or within rounding of it: callers test the distance exactly).
  template <class Fn>
  void forEachNear(double x, double d, Fn&& fn) const {
    const double lo = x - d - 1e-9, hi = x + d + 1e-9;
    auto it = std::lower_bound(v_.begin(), v_.end(), std::make_pair(lo, std::numeric_limits<int>::min()));
    for (; it != v_.end() && it->first <= hi; ++it) fn(it->second);
  }

 private:
  std::vector<std::pair<double, int>> v_;
};

}  // namespace

struct Tracker::Impl {
  TrackerOptions opt;
  const VisibilityOracle* oracle = nullptr;
  const ClutterMap* clutter = nullptr;
  const StaticEvidence* evidence = nullptr;
  std::function<bool(const Eigen::Vector2d&)> inside_site;
  std::vector<Track> tracks;
  /// Confirmed tracks deleted unseen within recall_window_s of their last
  /// detection, still predicted: their identities may be taken back.
  std::vector<Track> recallable;
  std::vector<TrackView> last_deleted;
  TrackerStats stats;
  int64_t now_ns = 0;
  bool started = false;
  int64_t next_id = 1;
  // Buffers reused by every update (no allocation per batch).
  std::vector<Vector4d> predicted, means;
  ByX established_by_x, live_by_x, merge_by_x;
  std::vector<Eigen::Vector2d> merge_positions;

  TrackView view(const Track& t) const {
    TrackView v;
    v.id = t.id;
    v.state = t.state;
    v.x = t.filter->mean();
    v.P = t.filter->covariance();
    v.born_ns = t.born_ns;
    v.last_seen_ns = t.last_seen_ns;
    v.hits = t.hits;
    v.held = t.held;
    v.by_shape = t.by_shape;
    for (std::size_t s = 0; s < t.seen_by_ns.size(); ++s)
      if (t.seen_by_ns[s] >= 0 && now_ns - t.seen_by_ns[s] <= kRecentNs) v.sensors_recent |= (uint64_t{1} << s);
    return v;
  }

  Eigen::Matrix2d measurementCovariance(const Measurement& m) const {
    const double s = opt.motion.min_measurement_sigma_m;
    Eigen::Matrix2d R = 0.5 * (m.R_m2 + m.R_m2.transpose()) + Eigen::Matrix2d::Identity() * s * s;
    return R;
  }

  /// Costs of tracks `rows` against measurements `cols`: d^2 + ln det S, or
  /// infeasible outside the gate.
  Eigen::MatrixXd costs(const std::vector<int>& rows, const std::vector<int>& cols,
                        const std::vector<Measurement>& ms, const std::vector<Eigen::Matrix2d>& Rs) const {
    Eigen::MatrixXd c(rows.size(), cols.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Track& t = tracks[rows[i]];
      const TrackFilter& f = *t.filter;
      const double coasted = std::max(0.0, seconds(now_ns - t.last_seen_ns) - opt.lifecycle.coast_after_s);
      const double max_d = opt.association.gate_max_distance_m + opt.association.gate_growth_mps * coasted;
      const Eigen::Vector2d p = f.mean().head<2>();
      const Eigen::Matrix2d Ppos = f.covariance().topLeftCorner<2, 2>();
      for (std::size_t j = 0; j < cols.size(); ++j) {
        const Measurement& m = ms[cols[j]];
        const Eigen::Vector2d nu = m.z_m - p;
        if (nu.norm() > max_d) {
          c(i, j) = kInfeasible;
          continue;
        }
        const Eigen::Matrix2d S = Ppos + Rs[cols[j]];
        const double d2 = nu.dot(S.ldlt().solve(nu));
        c(i, j) = d2 > opt.association.gate_chi2 ? kInfeasible : d2 + std::log(S.determinant());
      }
    }
    return c;
  }

  /// Distance from z to the nearest established track seen within
  /// coast_after_s (other than track `except`); +inf when there is none.
  double nearestFreshEstablished(const Eigen::Vector2d& z, int64_t t_ns, int except = -1) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < tracks.size(); ++k) {
      const Track& u = tracks[k];
      if (static_cast<int>(k) == except || !u.established()) continue;
      if (seconds(t_ns - u.last_seen_ns) > opt.lifecycle.coast_after_s) continue;
      best = std::min(best, (u.filter->mean().head<2>() - z).norm());
    }
    return best;
  }

  /// A track lost for a while (coasting) is not re-acquired on a detection
  /// right beside another track seen just now (closer to it than
  /// birth_exclusion_m and than to the lost track): that detection is the
  /// other person's second leg or something next to them, and the lost
  /// identity would jump onto them.
  bool reacquiresBesideOther(int track_index, const Eigen::Vector2d& z, int64_t t_ns) const {
    const auto& L = opt.lifecycle;
    const Track& t = tracks[track_index];
    if (seconds(t_ns - t.last_seen_ns) <= L.coast_after_s) return false;
    const double d_own = (t.filter->mean().head<2>() - z).norm();
    const double d = nearestFreshEstablished(z, t_ns, track_index);
    return d < L.birth_exclusion_m && d < d_own;
  }

  /// A weak detection (below beside_confirm_likelihood: a lone leg) within
  /// beside_distance_m of a confirmed track seen just now is taken as part of
  /// that person's outline (a trolley, a bag, an arm, a fragment): it may
  /// update an established track but neither starts nor feeds a tentative
  /// one. A second person there is born once the detector sees them whole.
  bool claimedByEstablished(const Measurement& m, int64_t t_ns) const {
    const auto& L = opt.lifecycle;
    if (L.beside_distance_m <= 0.0) return false;
    // Cut by a nearer cluster of its scan, no free space between: not seen
    // whole, the outline of whoever that cluster belongs to.
    if (L.beside_attached && m.attached && nearestFreshEstablished(m.attached_to_m, t_ns) < L.beside_distance_m)
      return true;
    if (m.likelihood >= L.beside_confirm_likelihood) return false;
    return nearestFreshEstablished(m.z_m, t_ns) < L.beside_distance_m;
  }

  /// Track `i` is in a close pass with another established track and
  /// detection z lies within pass_distance_m of that other track: z could be
  /// either person or both merged (AssociationOptions::pass_distance_m).
  /// `established_by_x`: the established tracks by predicted x (only those
  /// within pass_distance_m in x are looked at, not every track per hit).
  bool ambiguousInPass(int i, const Eigen::Vector2d& z, const std::vector<Vector4d>& predicted,
                       const ByX& established_by_x) const {
    const auto& A = opt.association;
    if (A.pass_distance_m <= 0.0 || !tracks[i].established()) return false;
    const Vector4d& xi = predicted[i];
    bool ambiguous = false;
    established_by_x.forEachNear(xi(0), A.pass_distance_m, [&](int k) {
      if (ambiguous || k == i) return;
      const Vector4d& xk = predicted[k];
      if ((xi.head<2>() - xk.head<2>()).norm() >= A.pass_distance_m) return;
      if ((xi.tail<2>() - xk.tail<2>()).norm() < A.pass_min_relative_speed_mps) return;
      if ((z - xk.head<2>()).norm() < A.pass_distance_m) ambiguous = true;
    });
    return ambiguous;
  }

  /// The established track (not i, no detection of this sensor yet:
  /// track_to_meas < 0, not already merged) that detection z on track i
  /// more likely merges with (AssociationOptions::merge_distance_m), or -1.
  /// `live_by_x`: established tracks by predicted x; `positions`: every
  /// track's predicted position (occluders for the oracle).
  int mergePartner(int i, const Measurement& m, const Eigen::Matrix2d& R, const std::vector<int>& track_to_meas,
                   const std::vector<char>& merged, const ByX& by_x,
                   const std::vector<Eigen::Vector2d>& positions) const {
    const auto& A = opt.association;
    if (A.merge_distance_m <= 0.0 || !tracks[i].established()) return -1;
    const Eigen::Vector2d pi = positions[i];
    const Eigen::Matrix2d Pi = tracks[i].filter->covariance().topLeftCorner<2, 2>();
    const Eigen::Vector2d nu_i = m.z_m - pi;
    const Eigen::Matrix2d Si = Pi + R;
    // -2 ln N(nu; 0, S) up to the common constant.
    const double alone = nu_i.dot(Si.ldlt().solve(nu_i)) + std::log(Si.determinant());
    double best = alone;
    int partner = -1;
    const Eigen::Matrix2d Rm = R + Eigen::Matrix2d::Identity() * A.merge_sigma_m * A.merge_sigma_m;
    by_x.forEachNear(pi(0), A.merge_distance_m, [&](int k) {
      if (k == i || track_to_meas[k] >= 0 || merged[k]) return;
      const Eigen::Vector2d pk = positions[k];
      if ((pk - pi).norm() >= A.merge_distance_m) return;
      if (oracle && oracle->query(m.sensor, pk, positions, k) == Visibility::kOccluded) return;  // hidden: not in the blob
      const Eigen::Matrix2d Pk = tracks[k].filter->covariance().topLeftCorner<2, 2>();
      const Eigen::Vector2d nu = m.z_m - 0.5 * (pi + pk);
      const Eigen::Matrix2d S = 0.25 * (Pi + Pk) + Rm;
      const double c = nu.dot(S.ldlt().solve(nu)) + std::log(S.determinant());
      if (c < best) {
        best = c;
        partner = k;
      }
    });
    return partner;
  }

  /// Detection m is the merged blob of tracks i and k: both are updated
  /// through H = [I/2, I/2] on their positions (priors independent), which
  /// for each track is a position update with z' = p + 2 nu and
  /// R' = P_other + 4 R_m (predicted quantities of both, before either update).
  void applyMergedHit(Track& ti, Track& tk, const Measurement& m, const Eigen::Matrix2d& R, int64_t stamp) {
    const auto& A = opt.association;
    const Eigen::Matrix2d Rm = R + Eigen::Matrix2d::Identity() * A.merge_sigma_m * A.merge_sigma_m;
    const Eigen::Vector2d pi = ti.filter->mean().head<2>(), pk = tk.filter->mean().head<2>();
    const Eigen::Matrix2d Pi = ti.filter->covariance().topLeftCorner<2, 2>();
    const Eigen::Matrix2d Pk = tk.filter->covariance().topLeftCorner<2, 2>();
    const Eigen::Vector2d nu = m.z_m - 0.5 * (pi + pk);
    Measurement mi = m, mk = m;
    mi.z_m = pi + 2.0 * nu;
    mk.z_m = pk + 2.0 * nu;
    applyHit(ti, mi, Pk + 4.0 * Rm, stamp);
    applyHit(tk, mk, Pi + 4.0 * Rm, stamp);
    ++stats.merged_updates;
  }

  /// What a detection on the track tells whether or not it is fused: the
  /// track was seen now, by this sensor, and is no longer coasting or hidden.
  void markSeen(Track& t, int sensor, int64_t stamp) {
    t.last_seen_ns = stamp;
    t.first_free_miss_ns = -1;
    t.hidden_from = 0;
    if (sensor >= 0 && sensor < kMaxSensors) {
      if (static_cast<int>(t.seen_by_ns.size()) <= sensor) t.seen_by_ns.resize(sensor + 1, -1);
      t.seen_by_ns[sensor] = stamp;
    }
    if (t.state == TrackState::kCoasting || t.state == TrackState::kOccluded) t.state = TrackState::kConfirmed;
  }

  void applyHit(Track& t, const Measurement& m, const Eigen::Matrix2d& R, int64_t stamp) {
    t.filter->update(m.z_m, R);
    t.filter->clampSpeed(opt.motion.max_speed_mps);
    t.hits += 1;
    t.held = false;
    t.seen_speed_mps = t.filter->mean().tail<2>().norm();
    t.travel_m = std::max(t.travel_m, (t.filter->mean().head<2>() - t.birth_m).norm());
    t.by_shape = t.by_shape || m.by_shape;
    // A person by shape on a cell the grid holds static is not a surface
    // (they stood there long enough to look like one).
    if (evidence && opt.lifecycle.static_support_hits > 0)
      t.static_hits = !m.by_shape && evidence->isStatic(m.z_m) ? t.static_hits + 1 : 0;
    markSeen(t, m.sensor, stamp);
  }

  /// A tentative track confirmed now inside the association gate of a
  /// recallable track (LifecycleOptions::recall_window_s) takes that
  /// identity back (the nearest by d^2 + ln det S); true when it did.
  bool recall(Track& t) {
    const auto& A = opt.association;
    const auto& L = opt.lifecycle;
    if (L.recall_window_s <= 0.0 || recallable.empty()) return false;
    const Eigen::Vector2d p = t.filter->mean().head<2>();
    const Eigen::Matrix2d P = t.filter->covariance().topLeftCorner<2, 2>();
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < recallable.size(); ++k) {
      const Track& r = recallable[k];
      const double coasted = std::max(0.0, seconds(now_ns - r.last_seen_ns) - L.coast_after_s);
      const Eigen::Vector2d nu = p - r.filter->mean().head<2>();
      if (nu.norm() > A.gate_max_distance_m + A.gate_growth_mps * coasted) continue;
      const Eigen::Matrix2d S = P + r.filter->covariance().topLeftCorner<2, 2>();
      const double d2 = nu.dot(S.ldlt().solve(nu));
      if (d2 > A.gate_chi2) continue;
      const double c = d2 + std::log(S.determinant());
      if (c < best_cost) {
        best_cost = c;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) return false;
    t.id = recallable[static_cast<std::size_t>(best)].id;
    t.by_shape = t.by_shape || recallable[static_cast<std::size_t>(best)].by_shape;
    recallable.erase(recallable.begin() + best);
    ++stats.recalled;
    return true;
  }

  /// Births from unassigned detections, never on top of a live track nor
  /// twice for one person.
  void births(const std::vector<Measurement>& ms, const std::vector<Eigen::Matrix2d>& Rs,
              const std::vector<char>& meas_used, int64_t t_ns) {
    const auto& L = opt.lifecycle;
    for (std::size_t j = 0; j < ms.size(); ++j) {
      if (meas_used[j]) continue;
      bool near = false;
      for (const Track& t : tracks)
        if ((t.filter->mean().head<2>() - ms[j].z_m).norm() < L.birth_exclusion_m) {
          near = true;
          break;
        }
      if (near) continue;
      Track t;
      t.id = next_id++;
      t.filter = makeTrackFilter(opt, ms[j].z_m, Rs[j], static_cast<uint64_t>(t.id));
      t.born_ns = t_ns;
      t.last_seen_ns = t_ns;
      t.birth_m = ms[j].z_m;
      t.by_shape = ms[j].by_shape;
      // A person by shape is no clutter of the site's, and needs no motion
      // where space was never seen free.
      t.on_clutter = !t.by_shape && clutter && clutter->isClutter(ms[j].z_m);
      if (!t.by_shape && evidence && L.unseen_free_needs_motion && !evidence->seenFree(ms[j].z_m)) t.on_clutter = true;
      if (!t.by_shape && evidence && L.static_support_hits > 0 && evidence->isStatic(ms[j].z_m)) t.static_hits = 1;
      t.hits = 1;
      if (ms[j].sensor >= 0 && ms[j].sensor < kMaxSensors) {
        t.seen_by_ns.assign(ms[j].sensor + 1, -1);
        t.seen_by_ns[ms[j].sensor] = t_ns;
      }
      if (L.confirm_hits <= 1 && L.confirm_min_age_s <= 0.0 && !t.on_clutter) {
        t.state = TrackState::kConfirmed;
        ++stats.confirmed_ever;
      }
      tracks.push_back(std::move(t));
      ++stats.births;
    }
  }

  void update(const MeasurementBatch& batch) {
    last_deleted.clear();
    const auto& L = opt.lifecycle;
    const int64_t stamp = batch.stamp_ns;
    double dt = 0.0;
    if (!started) {
      started = true;
      now_ns = stamp;
    } else if (stamp < now_ns) {
      ++stats.stale_batches;  // applied at the tracker's clock, never predicted backwards
    } else {
      dt = seconds(stamp - now_ns);
      now_ns = stamp;
    }
    const int64_t t_ns = now_ns;
    ++stats.updates;

    // 1. Predict (coasting tracks slow down: a person who vanished more
    //    likely stopped than kept walking through walls).
    const bool frame_moved = !batch.platform_motion_cov.isZero(0.0);
    recallable.erase(std::remove_if(recallable.begin(), recallable.end(),
                                    [&](const Track& r) {
                                      return seconds(t_ns - r.last_seen_ns) > L.recall_window_s;
                                    }),
                     recallable.end());
    for (auto* list : {&tracks, &recallable})
    for (Track& t : *list) {
      t.filter->predict(dt);
      if (frame_moved) {
        // The platform's uncertain motion moves every track's position in
        // the frame the measurements are placed in.
        const Eigen::Vector2d d = t.filter->mean().head<2>() - batch.platform_xy;
        Eigen::Matrix<double, 2, 3> J;
        J << 1.0, 0.0, -d.y(), 0.0, 1.0, d.x();
        t.filter->addPositionNoise(J * batch.platform_motion_cov * J.transpose());
      }
      if (opt.motion.coast_velocity_tau_s > 0.0 && dt > 0.0 && seconds(t_ns - t.last_seen_ns) > L.coast_after_s)
        t.filter->scaleVelocity(std::exp(-dt / opt.motion.coast_velocity_tau_s));
    }

    // 2. Measurements that count.
    std::vector<Measurement> ms;
    ms.reserve(batch.measurements.size());
    for (const Measurement& m : batch.measurements)
      if (m.likelihood >= opt.association.min_likelihood && m.z_m.allFinite() && m.R_m2.allFinite()) ms.push_back(m);
    stats.measurements += static_cast<int64_t>(ms.size());
    std::vector<Eigen::Matrix2d> Rs(ms.size());
    for (std::size_t j = 0; j < ms.size(); ++j) Rs[j] = measurementCovariance(ms[j]);
    // A lone leg on static clutter (with the clutter rule on) is the
    // clutter's flicker: it starts no track, feeds no tentative one and keeps
    // no standing one alive; a track walking over the spot may still take it.
    std::vector<char> flicker(ms.size(), 0);
    if (L.weak_clutter_ignored && clutter && L.confirm_min_travel_m > 0.0)
      for (std::size_t j = 0; j < ms.size(); ++j)
        flicker[j] = !ms[j].by_shape && ms[j].likelihood < L.beside_confirm_likelihood && clutter->isClutter(ms[j].z_m);

    // 3. Association, one sensor at a time (sequential updates within a
    //    batch: the same person seen by two sensors updates one track twice
    //    instead of competing for it), each in two stages: established tracks
    //    first, so that a tentative track never steals a confirmed identity's
    //    detection. Unassigned detections give births right away, so a second
    //    sensor's view of a new person joins the newborn track.
    std::vector<int> group_sensors;
    for (const Measurement& m : ms)
      if (std::find(group_sensors.begin(), group_sensors.end(), m.sensor) == group_sensors.end())
        group_sensors.push_back(m.sensor);
    std::sort(group_sensors.begin(), group_sensors.end());
    std::vector<char> hit;  // per track (index), hit in this batch
    for (int sensor : group_sensors) {
      hit.resize(tracks.size(), 0);
      std::vector<int> track_to_meas(tracks.size(), -1);
      std::vector<char> meas_used(ms.size(), 0);
      for (std::size_t j = 0; j < ms.size(); ++j) meas_used[j] = ms[j].sensor != sensor;
      for (int stage = 0; stage < 2; ++stage) {
        if (stage == 1)  // what established tracks left: weak detections beside one are theirs, flicker nobody's
          for (std::size_t j = 0; j < ms.size(); ++j)
            if (!meas_used[j] && (flicker[j] || claimedByEstablished(ms[j], t_ns))) {
              meas_used[j] = 1;
              stats.clutter_ignored += flicker[j];
            }
        std::vector<int> rows, cols;
        for (std::size_t i = 0; i < tracks.size(); ++i)
          if (tracks[i].established() == (stage == 0)) rows.push_back(static_cast<int>(i));
        for (std::size_t j = 0; j < ms.size(); ++j)
          if (!meas_used[j]) cols.push_back(static_cast<int>(j));
        if (rows.empty() || cols.empty()) continue;
        Eigen::MatrixXd c = costs(rows, cols, ms, Rs);
        if (stage == 0)
          for (std::size_t i = 0; i < rows.size(); ++i) {
            const Track& t = tracks[rows[i]];
            if (t.filter->mean().tail<2>().norm() >= L.stationary_speed_mps || t.seen_speed_mps >= L.stationary_speed_mps)
              continue;
            for (std::size_t j = 0; j < cols.size(); ++j)
              if (flicker[cols[j]]) c(i, j) = kInfeasible;  // flicker keeps no standing track alive
          }
        const std::vector<int> a = solveAssignment(c);
        for (std::size_t i = 0; i < rows.size(); ++i) {
          if (a[i] < 0) continue;
          if (reacquiresBesideOther(rows[i], ms[cols[a[i]]].z_m, t_ns)) continue;
          track_to_meas[rows[i]] = cols[a[i]];
          meas_used[cols[a[i]]] = 1;
        }
      }
      // The states every hit of this sensor is judged against (before any
      // of them is fused); buffers kept across batches.
      if (opt.association.pass_distance_m > 0.0) {
        predicted.resize(tracks.size());
        established_by_x.clear();
        for (std::size_t i = 0; i < tracks.size(); ++i) {
          predicted[i] = tracks[i].filter->mean();
          if (tracks[i].established()) established_by_x.add(predicted[i](0), static_cast<int>(i));
        }
        established_by_x.sort();
      }
      // Merged blobs: partners are chosen against the predictions (before
      // any hit of this sensor is fused).
      std::vector<int> merge_with;
      if (opt.association.merge_distance_m > 0.0) {
        merge_positions.resize(tracks.size());
        merge_by_x.clear();
        for (std::size_t i = 0; i < tracks.size(); ++i) {
          merge_positions[i] = tracks[i].filter->mean().head<2>();
          if (tracks[i].established()) merge_by_x.add(merge_positions[i](0), static_cast<int>(i));
        }
        merge_by_x.sort();
        merge_with.assign(tracks.size(), -1);
        std::vector<char> merged(tracks.size(), 0);
        for (std::size_t i = 0; i < tracks.size(); ++i) {
          if (track_to_meas[i] < 0 || merged[i]) continue;
          const int k = mergePartner(static_cast<int>(i), ms[track_to_meas[i]], Rs[track_to_meas[i]], track_to_meas,
                                     merged, merge_by_x, merge_positions);
          if (k < 0) continue;
          merge_with[i] = k;
          merged[i] = merged[k] = 1;
        }
      }
      for (std::size_t i = 0; i < tracks.size(); ++i)
        if (track_to_meas[i] >= 0) {
          const Measurement& m = ms[track_to_meas[i]];
          if (!merge_with.empty() && merge_with[i] >= 0) {
            applyMergedHit(tracks[i], tracks[merge_with[i]], m, Rs[track_to_meas[i]], t_ns);
            hit[i] = hit[merge_with[i]] = 1;
            continue;
          }
          if (ambiguousInPass(static_cast<int>(i), m.z_m, predicted, established_by_x)) {
            markSeen(tracks[i], m.sensor, t_ns);  // seen, not fused: it could be someone else's
            ++stats.pass_holds;
          } else {
            applyHit(tracks[i], m, Rs[track_to_meas[i]], t_ns);
          }
          hit[i] = 1;
        }
      births(ms, Rs, meas_used, t_ns);
      hit.resize(tracks.size(), 1);  // newborn tracks were seen
    }
    hit.resize(tracks.size(), 0);

    // 4. Missed tracks: ask every sensor of this batch whether it should have
    //    seen them.
    std::vector<Eigen::Vector2d> positions(tracks.size());
    for (std::size_t i = 0; i < tracks.size(); ++i) positions[i] = tracks[i].filter->mean().head<2>();
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (hit[i]) continue;
      Track& t = tracks[i];
      bool free = false, occupied = false;
      for (int s : batch.sensors) {
        const Visibility v = oracle ? oracle->query(s, positions[i], positions, static_cast<int>(i)) : Visibility::kFree;
        if (v == Visibility::kFree) free = true;
        if (v == Visibility::kOccupied) occupied = true;
        // This sensor's verdict replaces its last one (out of view or
        // occupied: it hides nothing); other sensors' verdicts stand.
        const uint64_t bit = uint64_t{1} << std::min(std::max(s, 0), 63);
        if (v == Visibility::kOccluded && (!inside_site || inside_site(positions[i])))
          t.hidden_from |= bit;
        else
          t.hidden_from &= ~bit;
      }
      if (free) t.hidden_from = 0;
      const double speed = t.filter->mean().tail<2>().norm();
      if (occupied && !free && t.established() && speed < L.stationary_speed_mps &&
          t.seen_speed_mps < L.stationary_speed_mps && (t.travel_m >= L.hold_min_travel_m || t.by_shape)) {
        // Standing person the detector no longer reports: hold it in place.
        t.last_occupied_ns = t_ns;
        const double hs = L.hold_sigma_m;
        t.filter->update(positions[i], Eigen::Matrix2d::Identity() * hs * hs);
        t.filter->scaleVelocity(0.5);
        t.held = true;
      } else if (free && t.first_free_miss_ns < 0) {
        t.first_free_miss_ns = t_ns;
      }
    }

    // 5. Life cycle.
    const int64_t recalled_before = stats.recalled;
    for (Track& t : tracks) {
      const double unseen = seconds(t_ns - t.last_seen_ns);
      const double age = seconds(t_ns - t.born_ns);
      const Matrix4d P = t.filter->covariance();
      const double pos_sigma = std::sqrt(std::max(P(0, 0), P(1, 1)));
      bool remove = false;
      if (t.state == TrackState::kTentative) {
        const bool enough_hits = t.hits >= L.confirm_hits;
        // Every hit so far on static structure: a surface, never a person.
        const bool on_structure = L.static_support_hits > 0 && t.static_hits >= t.hits && !t.by_shape;
        if (enough_hits && age >= L.confirm_min_age_s &&
            (!t.on_clutter || t.by_shape || t.travel_m >= L.confirm_min_travel_m) && !on_structure) {
          t.state = TrackState::kConfirmed;
          if (!recall(t)) ++stats.confirmed_ever;
        } else if ((!enough_hits && age > L.tentative_timeout_s) || unseen > L.tentative_max_unseen_s) {
          remove = true;
        }
      } else {
        const bool hold_ok = t.held && t.last_occupied_ns >= 0 && seconds(t_ns - t.last_occupied_ns) < 1.0 &&
                             unseen < L.max_hold_stationary_s;
        if (!hold_ok) t.held = false;
        // A held track is a person standing in view: confirmed, not coasting.
        // Unseen and hidden: occluded (published) for max_shown_occluded_s.
        if (unseen <= L.coast_after_s || hold_ok) t.state = TrackState::kConfirmed;
        else if (t.hidden_from != 0 && unseen <= L.max_shown_occluded_s) t.state = TrackState::kOccluded;
        else t.state = TrackState::kCoasting;
        if (hold_ok) {
          remove = false;
        } else if (t.first_free_miss_ns >= 0 && seconds(t_ns - t.first_free_miss_ns) > L.max_unseen_visible_s) {
          remove = true;
          t.recallable = true;
        } else if (unseen > L.max_unseen_occluded_s) {
          remove = true;
        } else if (pos_sigma > L.max_position_sigma_m) {
          remove = true;
        }
      }
      if (L.static_support_hits > 0 && t.static_hits >= L.static_support_hits) t.recallable = false;
      if (!remove && L.static_support_hits > 0 && t.static_hits >= L.static_support_hits) {
        remove = true;  // fed only by a surface that is always there
        if (t.established()) ++stats.static_support_lost;
      }
      if (remove) t.state = TrackState::kDeleted;
    }

    // A recalled identity is older than the tracks born since: keep the
    // tracks in id order (the duplicate rule keeps the older id).
    if (stats.recalled != recalled_before)
      std::stable_sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.id < b.id; });

    // 6. Near-duplicates: two tracks on one person (e.g. at the boundary of
    //    two sensors) for longer than duplicate_time_s: keep the older.
    //    Means are read once, and each track looks only at the tracks within
    //    duplicate_distance_m of it in x (sorted): all pairs were the hot
    //    spot with 200 people.
    means.resize(tracks.size());
    live_by_x.clear();
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      means[i] = tracks[i].filter->mean();
      if (tracks[i].state != TrackState::kDeleted) live_by_x.add(means[i](0), static_cast<int>(i));
    }
    live_by_x.sort();
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      Track& a = tracks[i];
      if (a.state == TrackState::kDeleted) continue;
      bool dup = false;
      const Vector4d& xa = means[i];
      live_by_x.forEachNear(xa(0), L.duplicate_distance_m, [&](int j) {
        if (dup || j == static_cast<int>(i)) return;
        const Track& b = tracks[j];
        if (b.state == TrackState::kDeleted || b.id > a.id) return;  // b must be older
        const Vector4d& xb = means[j];
        if (std::abs(xa(0) - xb(0)) >= L.duplicate_distance_m || std::abs(xa(1) - xb(1)) >= L.duplicate_distance_m)
          return;  // implies the distance test below fails
        if ((xa.head<2>() - xb.head<2>()).norm() < L.duplicate_distance_m &&
            (xa.tail<2>() - xb.tail<2>()).norm() < L.duplicate_speed_diff_mps &&
            (b.established() || !a.established()))
          dup = true;
      });
      if (!dup) {
        a.dup_since_ns = -1;
        continue;
      }
      if (a.dup_since_ns < 0) a.dup_since_ns = t_ns;
      if (a.state == TrackState::kTentative || seconds(t_ns - a.dup_since_ns) >= L.duplicate_time_s) {
        a.state = TrackState::kDeleted;
        ++stats.duplicates_removed;
      }
    }

    for (Track& t : tracks)
      if (t.state == TrackState::kDeleted) {
        last_deleted.push_back(view(t));
        if (t.recallable && L.recall_window_s > 0.0 && t.dup_since_ns < 0 &&
            seconds(t_ns - t.last_seen_ns) <= L.recall_window_s)
          recallable.push_back(std::move(t));
      }
    stats.deleted += static_cast<int64_t>(last_deleted.size());
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                [](const Track& t) { return t.state == TrackState::kDeleted; }),
                 tracks.end());

    int64_t confirmed = 0;
    for (const Track& t : tracks)
      if (t.established()) ++confirmed;
    stats.max_concurrent_confirmed = std::max(stats.max_concurrent_confirmed, confirmed);
  }
};

Tracker::Tracker(const TrackerOptions& options, const VisibilityOracle* oracle) : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  impl_->oracle = oracle;
}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

void Tracker::update(const MeasurementBatch& batch) { impl_->update(batch); }

std::vector<TrackView> Tracker::tracks() const {
  std::vector<TrackView> out;
  for (const Track& t : impl_->tracks) out.push_back(impl_->view(t));
  return out;  // ids are increasing in insertion order
}

std::vector<TrackView> Tracker::confirmedTracks() const {
  std::vector<TrackView> out;
  for (const Track& t : impl_->tracks)
    if (t.established()) out.push_back(impl_->view(t));
  return out;
}

const std::vector<TrackView>& Tracker::lastDeleted() const { return impl_->last_deleted; }
const TrackerStats& Tracker::stats() const { return impl_->stats; }
int64_t Tracker::nowNs() const { return impl_->now_ns; }
const TrackerOptions& Tracker::options() const { return impl_->opt; }
void Tracker::setOracle(const VisibilityOracle* oracle) { impl_->oracle = oracle; }
void Tracker::setClutterMap(const ClutterMap* clutter) { impl_->clutter = clutter; }
void Tracker::setStaticEvidence(const StaticEvidence* evidence) { impl_->evidence = evidence; }
void Tracker::setInsideSite(std::function<bool(const Eigen::Vector2d&)> inside) {
  impl_->inside_site = std::move(inside);
}

}  // namespace laflector::tracking
