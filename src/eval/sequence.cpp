#include "eval/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

namespace laflector::eval {
namespace {

/// Integers in numeric order first, then other ids in text order.
bool idLess(const std::string& a, const std::string& b) {
  char* ea = nullptr;
  char* eb = nullptr;
  const long long va = std::strtoll(a.c_str(), &ea, 10);
  const long long vb = std::strtoll(b.c_str(), &eb, 10);
  const bool na = !a.empty() && *ea == '\0', nb = !b.empty() && *eb == '\0';
  if (na && nb) return va != vb ? va < vb : a < b;
  if (na != nb) return na;
  return a < b;
}

/// Renumbers dense ids so that index order is id order (readable output).
void sortIds(std::vector<std::string>& ids, std::vector<Frame>& frames, std::vector<int> Frame::*member) {
  std::vector<int> order(ids.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return idLess(ids[a], ids[b]); });
  std::vector<int> new_index(ids.size());
  std::vector<std::string> sorted(ids.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[order[k]] = static_cast<int>(k);
    sorted[k] = ids[order[k]];
  }
  ids = std::move(sorted);
  for (Frame& f : frames)
    for (int& i : f.*member) i = new_index[i];
}

}  // namespace

Sequence buildSequence(const std::vector<GtSample>& gt, const std::vector<TrackSample>& tracks,
                       double time_tolerance_s, const GtFilter& filter) {
  Sequence seq;
  // Frames: distinct GT times, sorted. Dense person ids in order of first time.
  std::vector<std::size_t> order(gt.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gt[a].t_s < gt[b].t_s; });
  std::map<std::string, int> person_index;
  std::set<int> in_frame;
  for (std::size_t k : order) {
    const GtSample& s = gt[k];
    if (seq.frames.empty() || seq.frames.back().t_s != s.t_s) {
      seq.frames.emplace_back();
      seq.frames.back().t_s = s.t_s;
      in_frame.clear();
    }
    if ((filter.exclude_sitting && !s.in_scan_plane) || (filter.exclude_unseen && !s.seen)) {
      ++seq.excluded_gt_rows;
      seq.frames.back().excluded_pos.push_back(s.p);
      continue;
    }
    auto it = person_index.find(s.person_id);
    if (it == person_index.end()) {
      it = person_index.emplace(s.person_id, static_cast<int>(seq.person_ids.size())).first;
      seq.person_ids.push_back(s.person_id);
    }
    if (!in_frame.insert(it->second).second) {
      ++seq.duplicate_gt_rows;
      continue;
    }
    seq.frames.back().gt.push_back(it->second);
    seq.frames.back().gt_pos.push_back(s.p);
    ++seq.num_gt_samples;
  }

  if (filter.fill_empty_frames && seq.frames.size() >= 3) {
    std::vector<double> dt;
    for (std::size_t k = 1; k < seq.frames.size(); ++k) dt.push_back(seq.frames[k].t_s - seq.frames[k - 1].t_s);
    std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
    const double period = dt[dt.size() / 2];
    if (period > 0) {
      std::vector<Frame> filled;
      for (std::size_t k = 0; k < seq.frames.size(); ++k) {
        if (k > 0 && seq.frames[k].t_s - seq.frames[k - 1].t_s > 1.5 * period) {
          const double t0 = seq.frames[k - 1].t_s;
          for (int n = 1; t0 + n * period < seq.frames[k].t_s - 0.5 * period; ++n) {
            filled.emplace_back();
            filled.back().t_s = t0 + n * period;
            ++seq.filled_frames;
          }
        }
        filled.push_back(std::move(seq.frames[k]));
      }
      seq.frames = std::move(filled);
    }
  }

  // Track rows -> nearest frame; keep per (frame, track id) the row nearest in time.
  struct Best {
    double dt;
    std::size_t row;
  };
  std::map<std::pair<std::size_t, std::string>, Best> best;
  // Inclusive to 1 us: at absolute times (1.7e9 s) a double's step is 0.24 us,
  // so "t + 0.05" read from text may land a few steps beyond 0.05 s away.
  const double tol = time_tolerance_s + 1e-6;
  for (std::size_t r = 0; r < tracks.size(); ++r) {
    const double t = tracks[r].t_s;
    auto it = std::lower_bound(seq.frames.begin(), seq.frames.end(), t,
                               [](const Frame& f, double v) { return f.t_s < v; });
    std::size_t f = seq.frames.size();
    double dt = 0.0;
    if (it != seq.frames.end()) {
      f = static_cast<std::size_t>(it - seq.frames.begin());
      dt = it->t_s - t;
    }
    if (it != seq.frames.begin()) {
      const auto prev = it - 1;
      if (f == seq.frames.size() || t - prev->t_s <= dt) {  // tie -> earlier frame
        f = static_cast<std::size_t>(prev - seq.frames.begin());
        dt = t - prev->t_s;
      }
    }
    if (f == seq.frames.size() || dt > tol) {
      ++seq.track_rows_outside_tolerance;
      continue;
    }
    const auto key = std::make_pair(f, tracks[r].track_id);
    auto b = best.find(key);
    if (b == best.end()) {
      best.emplace(key, Best{dt, r});
    } else {
      ++seq.duplicate_track_rows;
      if (dt < b->second.dt) b->second = Best{dt, r};
    }
  }
  // Dense track ids in order of first scored frame (then id), for stable output.
  std::map<std::string, int> track_index;
  auto nearest = [](const std::vector<Point>& pts, const Point& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const Point& q : pts) d = std::min(d, std::hypot(q.x_m - p.x_m, q.y_m - p.y_m));
    return d;
  };
  for (const auto& [key, b] : best) {
    const Frame& fr0 = seq.frames[key.first];
    if (!fr0.excluded_pos.empty()) {
      const Point& p = tracks[b.row].p;
      const double d_ex = nearest(fr0.excluded_pos, p);
      if (d_ex <= filter.excluded_radius_m && d_ex < nearest(fr0.gt_pos, p)) {
        ++seq.track_rows_on_excluded;
        continue;
      }
    }
    auto it = track_index.find(key.second);
    if (it == track_index.end()) {
      it = track_index.emplace(key.second, static_cast<int>(seq.track_ids.size())).first;
      seq.track_ids.push_back(key.second);
    }
    Frame& fr = seq.frames[key.first];
    fr.trk.push_back(it->second);
    fr.trk_pos.push_back(tracks[b.row].p);
    ++seq.num_track_samples;
  }
  sortIds(seq.person_ids, seq.frames, &Frame::gt);
  sortIds(seq.track_ids, seq.frames, &Frame::trk);
  return seq;
}

}  // namespace laflector::eval
