#include "tracking/identity_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace laflector::tracking {

namespace {

int64_t nanos(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
double secs(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

IdentityRepair::IdentityRepair(const SmoothingOptions& options, Sink sink)
    : options_(options), sink_(std::move(sink)) {}

void IdentityRepair::push(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks) {
  if (!frames_.empty() && stamp_ns < frames_.back().stamp_ns) stamp_ns = frames_.back().stamp_ns;  // never backwards
  Frame f{stamp_ns, update_seq, tracks, {}};
  f.raw.reserve(tracks.size());
  for (TrackView& t : f.tracks) {
    f.raw.push_back(t.id);
    last_seen_[t.id] = stamp_ns;
    first_seen_.try_emplace(t.id, stamp_ns);
    const auto it = label_.find(t.id);
    if (it != label_.end()) t.id = it->second;
  }
  ++frame_counter_;

  // Encounters: published tracks closer than swap_distance_m (sorted by x,
  // only neighbours in x are compared).
  const double d_max = options_.swap_distance_m;
  std::vector<std::pair<double, int>> by_x;
  for (std::size_t k = 0; k < f.tracks.size(); ++k)
    if (isPublished(f.tracks[k].state)) by_x.emplace_back(f.tracks[k].x(0), static_cast<int>(k));
  std::sort(by_x.begin(), by_x.end());
  for (std::size_t i = 0; i < by_x.size(); ++i)
    for (std::size_t j = i + 1; j < by_x.size() && by_x[j].first - by_x[i].first < d_max; ++j) {
      const TrackView& u = f.tracks[by_x[i].second];
      const TrackView& w = f.tracks[by_x[j].second];
      const double d = (u.x.head<2>() - w.x.head<2>()).norm();
      if (d >= d_max) continue;
      const int64_t ra = f.raw[by_x[i].second], rb = f.raw[by_x[j].second];
      const auto key = std::minmax(ra, rb);
      auto [it, fresh] = open_.try_emplace(key);
      Encounter& e = it->second;
      if (fresh) {
        e.a = key.first;
        e.b = key.second;
        e.start_ns = stamp_ns;
        e.closest_m = d;
        e.closest_ns = stamp_ns;
      }
      e.end_ns = stamp_ns;
      e.refreshed = frame_counter_;
      if (d < e.closest_m) {
        e.closest_m = d;
        e.closest_ns = stamp_ns;
      }
      if (secs(e.end_ns - e.start_ns) > options_.swap_max_encounter_s) e.too_long = true;  // walking together
    }
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->second.refreshed == frame_counter_) {
      ++it;
      continue;
    }
    if (!it->second.too_long) pending_.push_back(it->second);
    it = open_.erase(it);
  }
  frames_.push_back(std::move(f));
  max_held_ = std::max(max_held_, frames_.size());

  // Encounters whose window after has been seen.
  const int64_t window_ns = nanos(options_.swap_window_s);
  const int64_t birth_ns = nanos(options_.swap_birth_window_s);
  std::sort(pending_.begin(), pending_.end(),
            [](const Encounter& x, const Encounter& y) { return x.closest_ns < y.closest_ns; });
  std::vector<Encounter> waiting;
  for (const Encounter& e : pending_) {
    if (e.end_ns + window_ns + birth_ns <= stamp_ns) decide(e);
    else waiting.push_back(e);
  }
  pending_.swap(waiting);

  // Held: the longest encounter and its two windows (every decision comes
  // before its frames leave).
  const int64_t hold_ns =
      nanos(options_.swap_max_encounter_s + 2.0 * options_.swap_window_s + options_.swap_birth_window_s + 0.5);
  if (stamp_ns - frames_.front().stamp_ns > hold_ns) release(stamp_ns - hold_ns);
}

void IdentityRepair::flush() {
  for (const auto& [key, e] : open_)
    if (!e.too_long) pending_.push_back(e);
  open_.clear();
  std::sort(pending_.begin(), pending_.end(),
            [](const Encounter& x, const Encounter& y) { return x.closest_ns < y.closest_ns; });
  for (const Encounter& e : pending_) decide(e);  // a window cut short by the end fails the fit's coverage test
  pending_.clear();
  if (!frames_.empty()) release(frames_.back().stamp_ns + 1);
}

bool IdentityRepair::fit(int64_t raw, int64_t t0_ns, int64_t t1_ns, int64_t ref_ns, Motion& m) const {
  // Least-squares line through the track's published positions in [t0, t1].
  double n = 0, st = 0, stt = 0;
  Eigen::Vector2d sp(0, 0), stp(0, 0);
  int64_t first = -1, last = -1;
  // Held frames are in stamp order: start at the first of the window.
  const auto from = std::lower_bound(frames_.begin(), frames_.end(), t0_ns,
                                     [](const Frame& f, int64_t t) { return f.stamp_ns < t; });
  for (auto it = from; it != frames_.end(); ++it) {
    const Frame& f = *it;
    if (f.stamp_ns > t1_ns) break;
    for (std::size_t k = 0; k < f.raw.size(); ++k) {
      if (f.raw[k] != raw || !isPublished(f.tracks[k].state)) continue;
      const double t = secs(f.stamp_ns - ref_ns);
      const Eigen::Vector2d p = f.tracks[k].x.head<2>();
      n += 1;
      st += t;
      stt += t * t;
      sp += p;
      stp += t * p;
      if (first < 0) first = f.stamp_ns;
      last = f.stamp_ns;
      break;
    }
  }
  // At least 5 positions covering 60 % of the window.
  if (n < 5 || secs(last - first) < 0.6 * secs(t1_ns - t0_ns)) return false;
  const double var = stt - st * st / n;
  if (var <= 1e-12) return false;
  m.v = (stp - st * sp / n) / var;
  m.p = sp / n - m.v * (st / n);  // at t = 0 (ref_ns)
  return true;
}

double IdentityRepair::cost(const Motion& before, const Motion& after, double g) const {
  const double q = options_.swap_accel_psd_m2ps3;
  const double sp2 = 0.05 * 0.05 + q * g * g * g / 3.0, sv2 = 0.1 * 0.1 + q * g;
  const Eigen::Vector2d fwd = before.p + before.v * g - after.p;
  const Eigen::Vector2d bwd = after.p - after.v * g - before.p;
  return (fwd.squaredNorm() + bwd.squaredNorm()) / (2.0 * sp2) + (before.v - after.v).squaredNorm() / sv2;
}

void IdentityRepair::decide(const Encounter& e) {
  const int64_t w = nanos(options_.swap_window_s);
  Motion pa, pb, qa, qb;
  if (!fit(e.a, e.start_ns - w, e.start_ns, e.start_ns, pa) || !fit(e.b, e.start_ns - w, e.start_ns, e.start_ns, pb))
    return;
  const bool a_after = fit(e.a, e.end_ns, e.end_ns + w, e.end_ns, qa);
  const bool b_after = fit(e.b, e.end_ns, e.end_ns + w, e.end_ns, qb);
  if (a_after != b_after && options_.swap_birth_window_s > 0.0) {
    decideWithBirth(e, pa, pb, a_after);
    return;
  }
  if (!a_after || !b_after) return;
  ++judged_;
  const double g = secs(e.end_ns - e.start_ns);
  const double keep = cost(pa, qa, g) + cost(pb, qb, g);
  const double swap = cost(pa, qb, g) + cost(pb, qa, g);
  if (keep - swap < options_.swap_min_evidence) return;
  exchange(e.a, e.b, e.closest_ns);
  ++swaps_;
}

void IdentityRepair::decideWithBirth(const Encounter& e, const Motion& pa, const Motion& pb, bool a_goes_on) {
  // s: the track that goes on, d: the one that ended in (or just after) the
  // encounter; c: a track born after d's last row, at most birth_window
  // after the encounter's end, whose first swap_window_s is its after piece.
  const int64_t w = nanos(options_.swap_window_s);
  const int64_t s = a_goes_on ? e.a : e.b, d = a_goes_on ? e.b : e.a;
  const Motion& ps = a_goes_on ? pa : pb;
  const Motion& pd = a_goes_on ? pb : pa;
  Motion qs;
  if (!fit(s, e.end_ns, e.end_ns + w, e.end_ns, qs)) return;
  // d ended: no published row after the encounter (else its fit failed for coverage: not judged).
  int64_t d_last = -1;
  for (const Frame& f : frames_)
    for (std::size_t k = 0; k < f.raw.size(); ++k)
      if (f.raw[k] == d && isPublished(f.tracks[k].state)) d_last = f.stamp_ns;
  if (d_last < 0 || d_last > e.end_ns) return;
  const double g_s = secs(e.end_ns - e.start_ns);
  const int64_t born_from = std::max(e.start_ns, d_last + 1), born_to = e.end_ns + nanos(options_.swap_birth_window_s);
  double best_margin = -std::numeric_limits<double>::infinity();
  int64_t best_c = -1;
  for (const auto& [c, first] : first_seen_) {
    if (c == e.a || c == e.b || first < born_from || first > born_to) continue;
    // c goes on past its window (a track that lives only that long is no one's after piece).
    if (!publishedAfter(c, first + w)) continue;
    Motion qc;
    if (!fit(c, first, first + w, first, qc)) continue;
    const double g_c = secs(first - e.start_ns);
    const double keep = cost(ps, qs, g_s) + cost(pd, qc, g_c);
    const double swap = cost(ps, qc, g_c) + cost(pd, qs, g_s);
    if (keep - swap > best_margin) {
      best_margin = keep - swap;
      best_c = c;
    }
  }
  if (best_c < 0) return;
  ++judged_;
  if (best_margin < options_.swap_min_evidence) return;
  // After d's last row: s carries d's identity, c carries s's (d, ended, c's).
  const int64_t from_ns = d_last + 1;  // c is born after it
  const int64_t ls = labelAt(s, from_ns), ld = labelAt(d, from_ns), lc = labelAt(best_c, from_ns);
  if (ls == ld || ls == lc || ld == lc) return;
  permute({{ls, ld}, {lc, ls}, {ld, lc}}, from_ns);
  ++swaps_;
  ++birth_swaps_;
}

bool IdentityRepair::publishedAfter(int64_t raw, int64_t t_ns) const {
  for (auto f = frames_.rbegin(); f != frames_.rend() && f->stamp_ns > t_ns; ++f)
    for (std::size_t k = 0; k < f->raw.size(); ++k)
      if (f->raw[k] == raw && isPublished(f->tracks[k].state)) return true;
  return false;
}

int64_t IdentityRepair::labelAt(int64_t raw, int64_t from_ns) const {
  for (const Frame& f : frames_) {
    if (f.stamp_ns < from_ns) continue;
    for (std::size_t k = 0; k < f.raw.size(); ++k)
      if (f.raw[k] == raw) return f.tracks[k].id;
  }
  const auto it = label_.find(raw);
  return it != label_.end() ? it->second : raw;
}

void IdentityRepair::permute(const std::map<int64_t, int64_t>& sigma, int64_t from_ns) {
  auto mapped = [&](int64_t id) {
    const auto it = sigma.find(id);
    return it != sigma.end() ? it->second : id;
  };
  for (Frame& f : frames_) {
    if (f.stamp_ns < from_ns) continue;
    for (TrackView& t : f.tracks) t.id = mapped(t.id);
  }
  // Future frames: every raw id that now carries one of those labels (itself by default).
  for (const auto& [from, to] : sigma) {
    (void)to;
    if (last_seen_.count(from)) label_.try_emplace(from, from);
  }
  for (auto& [raw, label] : label_) label = mapped(label);
}

void IdentityRepair::exchange(int64_t raw_a, int64_t raw_b, int64_t from_ns) {
  // The identities the two tracks carry at from_ns, exchanged wherever they
  // appear from then on (labels are a permutation: composes in any order).
  auto labelAt = [&](int64_t raw) {
    int64_t label = raw;
    for (const Frame& f : frames_) {
      if (f.stamp_ns < from_ns) continue;
      for (std::size_t k = 0; k < f.raw.size(); ++k)
        if (f.raw[k] == raw) return f.tracks[k].id;
    }
    const auto it = label_.find(raw);
    if (it != label_.end()) label = it->second;
    return label;
  };
  const int64_t la = labelAt(raw_a), lb = labelAt(raw_b);
  if (la == lb) return;
  auto swapped = [&](int64_t id) { return id == la ? lb : id == lb ? la : id; };
  for (Frame& f : frames_) {
    if (f.stamp_ns < from_ns) continue;
    for (TrackView& t : f.tracks) t.id = swapped(t.id);
  }
  // Future frames: every raw id that now carries la or lb (itself by default).
  for (int64_t raw : {raw_a, raw_b}) label_.try_emplace(raw, raw);
  for (auto& [raw, label] : label_) label = swapped(label);
}

void IdentityRepair::release(int64_t until_ns) {
  while (!frames_.empty() && frames_.front().stamp_ns < until_ns) {
    const Frame& f = frames_.front();
    sink_(f.stamp_ns, f.update_seq, f.tracks);
    frames_.pop_front();
  }
  // Forget raw ids no held frame mentions any more.
  const int64_t oldest = frames_.empty() ? std::numeric_limits<int64_t>::max() : frames_.front().stamp_ns;
  for (auto it = last_seen_.begin(); it != last_seen_.end();) {
    if (it->second < oldest) {
      label_.erase(it->first);
      first_seen_.erase(it->first);
      it = last_seen_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace laflector::tracking
