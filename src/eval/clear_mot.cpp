#include "eval/clear_mot.h"

#include <cmath>
#include <limits>
#include <map>

#include "eval/assignment.h"

namespace laflector::eval {

double distanceM(const Point& a, const Point& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

ClearMotResult computeClearMot(const Sequence& seq, const MatchOptions& options) {
  ClearMotResult r;
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t np = seq.person_ids.size();
  r.persons.resize(np);
  r.frame_matches.resize(seq.frames.size());
  std::vector<int> last_track(np, -1);       // py-motmetrics' m[o]
  std::vector<char> matched_before(np, 0);   // for fragmentations
  std::vector<char> missed_since_match(np, 0);
  std::vector<std::map<int, int64_t>> per_track(np);
  std::map<int, int> track_last_person;      // dense track -> person it was last matched to

  for (std::size_t fi = 0; fi < seq.frames.size(); ++fi) {
    const Frame& f = seq.frames[fi];
    const int ng = static_cast<int>(f.gt.size());
    const int nt = static_cast<int>(f.trk.size());
    CostMatrix d(ng, nt, inf);
    for (int i = 0; i < ng; ++i)
      for (int j = 0; j < nt; ++j) {
        const double dist = distanceM(f.gt_pos[i], f.trk_pos[j]);
        if (dist <= options.threshold_m) d.at(i, j) = dist;
      }
    std::vector<char> gt_used(ng, 0), trk_used(nt, 0);
    auto& matches = r.frame_matches[fi];
    // 1. Keep last correspondences still within the threshold.
    for (int i = 0; i < ng; ++i) {
      const int prev = last_track[f.gt[i]];
      if (prev < 0) continue;
      for (int j = 0; j < nt; ++j) {
        if (trk_used[j] || f.trk[j] != prev) continue;
        if (std::isfinite(d.at(i, j))) {
          gt_used[i] = trk_used[j] = 1;
          matches.push_back({i, j, d.at(i, j), false});
        }
        break;
      }
    }
    // 2. Assignment among the rest.
    CostMatrix rest = d;
    for (int i = 0; i < ng; ++i)
      for (int j = 0; j < nt; ++j)
        if (gt_used[i] || trk_used[j]) rest.at(i, j) = inf;
    for (const auto& [i, j] : solveAssignment(rest)) {
      const int p = f.gt[i];
      const bool sw = last_track[p] >= 0 && last_track[p] != f.trk[j];
      gt_used[i] = trk_used[j] = 1;
      matches.push_back({i, j, d.at(i, j), sw});
      if (sw) {
        IdSwitch s;
        s.frame = fi;
        s.person = p;
        s.from_track = last_track[p];
        s.to_track = f.trk[j];
        const auto it = track_last_person.find(f.trk[j]);
        s.to_was_person = it == track_last_person.end() ? -1 : it->second;
        for (int k = 0; k < nt; ++k)
          if (f.trk[k] == s.from_track) {
            s.from_present = true;
            s.from_distance_m = distanceM(f.gt_pos[i], f.trk_pos[k]);
          }
        r.switches.push_back(s);
      }
      last_track[p] = f.trk[j];
    }
    // Tallies.
    for (const FrameMatch& m : matches) {
      const int p = f.gt[m.gt_slot];
      PersonTrackStats& ps = r.persons[p];
      ++ps.frames_matched;
      ++per_track[p][f.trk[m.trk_slot]];
      track_last_person[f.trk[m.trk_slot]] = p;
      r.sum_distance_m += m.distance_m;
      if (m.id_switch) {
        ++r.id_switches;
        ++ps.id_switches;
      }
      if (matched_before[p] && missed_since_match[p]) {
        ++ps.fragmentations;
        ++r.fragmentations;
      }
      matched_before[p] = 1;
      missed_since_match[p] = 0;
    }
    for (int i = 0; i < ng; ++i) {
      ++r.persons[f.gt[i]].frames_present;
      if (!gt_used[i]) {
        ++r.misses;
        if (matched_before[f.gt[i]]) missed_since_match[f.gt[i]] = 1;
      }
    }
    for (int j = 0; j < nt; ++j)
      if (!trk_used[j]) ++r.false_positives;
    r.matches += static_cast<int64_t>(matches.size());
    r.num_gt_samples += ng;
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.mota = r.num_gt_samples > 0
               ? 1.0 - static_cast<double>(r.misses + r.false_positives + r.id_switches) / r.num_gt_samples
               : nan;
  r.motp_m = r.matches > 0 ? r.sum_distance_m / r.matches : nan;
  for (std::size_t p = 0; p < np; ++p) {
    PersonTrackStats& ps = r.persons[p];
    for (const auto& [trk, n] : per_track[p])
      if (n > ps.dominant_frames) {
        ps.dominant_frames = n;
        ps.dominant_track = trk;
      }
    ps.distinct_tracks = static_cast<int64_t>(per_track[p].size());
    if (ps.frames_present == 0) continue;
    const double ratio = static_cast<double>(ps.frames_matched) / ps.frames_present;
    if (ratio >= 0.8) ++r.mostly_tracked;
    else if (ratio < 0.2) ++r.mostly_lost;
    else ++r.partially_tracked;
  }
  // Tracks never paired with anyone in any scored frame.
  std::vector<char> matched(seq.track_ids.size(), 0);
  for (std::size_t fi = 0; fi < seq.frames.size(); ++fi)
    for (const FrameMatch& fm : r.frame_matches[fi]) matched[static_cast<std::size_t>(seq.frames[fi].trk[fm.trk_slot])] = 1;
  for (char m : matched) r.unmatched_tracks += m ? 0 : 1;
  return r;
}

}  // namespace laflector::eval
