#include "analytics/analytics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common/error.h"
#include "common/strict_yaml.h"

namespace laflector::analytics {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d pos(const TrackSample& s) { return {s.x_m, s.y_m}; }

/// Splits a track's samples into spans of presence at gaps > max_gap.
/// Returns [first, last] sample index pairs.
std::vector<std::pair<std::size_t, std::size_t>> spanIndices(const Track& t, double max_gap_s) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (t.samples.empty()) return out;
  std::size_t b = 0;
  for (std::size_t i = 1; i < t.samples.size(); ++i) {
    if (t.samples[i].t_s - t.samples[i - 1].t_s > max_gap_s) {
      out.emplace_back(b, i - 1);
      b = i;
    }
  }
  out.emplace_back(b, t.samples.size() - 1);
  return out;
}

/// Time at which the straight path from s0 to s1 first changes zone
/// membership (bisection; `in0` is the membership at s0).
double crossingTime(const std::vector<Eigen::Vector2d>& poly, const TrackSample& s0, const TrackSample& s1,
                    bool in0) {
  double lo = 0.0, hi = 1.0;
  const Eigen::Vector2d p0 = pos(s0), p1 = pos(s1);
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (insidePolygon(poly, p0 + mid * (p1 - p0)) == in0) lo = mid; else hi = mid;
  }
  return s0.t_s + 0.5 * (lo + hi) * (s1.t_s - s0.t_s);
}

std::vector<ZoneVisit> zoneVisits(const site::Zone& zone, const Track& t, double max_gap_s) {
  std::vector<ZoneVisit> visits;
  for (const auto& [b, e] : spanIndices(t, max_gap_s)) {
    bool in = insidePolygon(zone.polygon, pos(t.samples[b]));
    double enter = t.samples[b].t_s;
    for (std::size_t i = b + 1; i <= e; ++i) {
      const bool in1 = insidePolygon(zone.polygon, pos(t.samples[i]));
      if (in1 != in) {
        const double tc = crossingTime(zone.polygon, t.samples[i - 1], t.samples[i], in);
        if (in) visits.push_back({t.id, enter, tc});
        else enter = tc;
        in = in1;
      }
    }
    if (in) visits.push_back({t.id, enter, t.samples[e].t_s});
  }
  return visits;
}

/// Largest number of [begin, end] intervals covering one instant (closed
/// intervals: one ending where another begins counts both) and when.
std::pair<int, double> maxOverlap(const std::vector<std::pair<double, double>>& iv) {
  std::vector<std::pair<double, int>> ev;
  ev.reserve(iv.size() * 2);
  for (const auto& [b, e] : iv) {
    ev.emplace_back(b, +1);
    ev.emplace_back(e, -1);
  }
  std::sort(ev.begin(), ev.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return a.second > b.second;  // starts before ends at the same instant
  });
  int cur = 0, best = 0;
  double when = 0.0;
  for (const auto& [t, d] : ev) {
    cur += d;
    if (cur > best) {
      best = cur;
      when = t;
    }
  }
  return {best, when};
}

/// Adds +1 to every grid step k with t0 + k*step in [b, e].
void markSteps(std::vector<int>& diff, double t0, double step, double b, double e) {
  const int n = static_cast<int>(diff.size()) - 1;
  const int k0 = std::max(0, static_cast<int>(std::ceil((b - t0) / step - 1e-9)));
  const int k1 = std::min(n - 1, static_cast<int>(std::floor((e - t0) / step + 1e-9)));
  if (k1 < k0) return;
  diff[static_cast<std::size_t>(k0)] += 1;
  diff[static_cast<std::size_t>(k1 + 1)] -= 1;
}

/// Position of a track at time t when it is present then (interpolated
/// between samples no further apart than max_gap). `cursor` only moves forward.
bool positionAt(const Track& tr, double t, double max_gap_s, std::size_t& cursor, Eigen::Vector2d& p) {
  const auto& s = tr.samples;
  while (cursor + 1 < s.size() && s[cursor + 1].t_s <= t) ++cursor;
  if (t < s[cursor].t_s) return false;
  if (cursor + 1 == s.size()) {
    if (t == s[cursor].t_s) {
      p = pos(s[cursor]);
      return true;
    }
    return false;
  }
  const double dt = s[cursor + 1].t_s - s[cursor].t_s;
  if (dt > max_gap_s) {
    if (t != s[cursor].t_s) return false;
    p = pos(s[cursor]);
    return true;
  }
  const double a = (t - s[cursor].t_s) / dt;
  p = (1.0 - a) * pos(s[cursor]) + a * pos(s[cursor + 1]);
  return true;
}

void fillZoneStats(ZoneStats& z) {
  std::sort(z.visits.begin(), z.visits.end(),
            [](const ZoneVisit& a, const ZoneVisit& b) { return a.enter_s < b.enter_s; });
  z.entries = static_cast<int>(z.visits.size());
  std::vector<double> d;
  std::vector<int64_t> ids;
  std::vector<std::pair<double, double>> iv;
  for (const auto& v : z.visits) {
    d.push_back(v.duration());
    ids.push_back(v.track_id);
    iv.emplace_back(v.enter_s, v.exit_s);
  }
  std::sort(ids.begin(), ids.end());
  z.unique_visitors = static_cast<int>(std::unique(ids.begin(), ids.end()) - ids.begin());
  z.max_concurrent = maxOverlap(iv).first;
  if (d.empty()) return;
  std::sort(d.begin(), d.end());
  for (double x : d) z.dwell_total_s += x;
  z.dwell_mean_s = z.dwell_total_s / static_cast<double>(d.size());
  const std::size_t n = d.size();
  z.dwell_median_s = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  z.dwell_max_s = d.back();
}

void checkOptions(const AnalyticsOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(std::string("analytics option ") + name + " must be > 0");
  };
  positive(o.max_gap_s, "max_gap_s");
  positive(o.occupancy_step_s, "occupancy_step_s");
  positive(o.heatmap_cell_m, "heatmap_cell_m");
  positive(o.proximity_step_s, "proximity_step_s");
  if (o.proximity_distance_m < 0 || o.line_hysteresis_m < 0 || o.zone_exit_grace_s < 0 ||
      o.min_track_duration_s < 0 || o.heatmap_margin_m < 0) {
    throw ConfigError("analytics options: distances and durations must be >= 0");
  }
}

}  // namespace

double Heatmap::maxValue() const {
  double m = 0.0;
  for (double v : seconds) m = std::max(m, v);
  return m;
}

LineCounter::LineCounter(site::CountingLine line, double hysteresis_m)
    : line_(std::move(line)), hysteresis_m_(hysteresis_m) {}

void LineCounter::forget(int64_t track_id) { states_.erase(track_id); }

bool LineCounter::update(int64_t track_id, double t_s, const Eigen::Vector2d& p, LineCrossing* crossing) {
  const Eigen::Vector2d ab = line_.b - line_.a;
  const double len = ab.norm();
  if (len < 1e-9) return false;
  const double d = cross2(ab, p - line_.a) / len;  // > 0: left of a->b
  if (std::abs(d) <= hysteresis_m_) return false;
  const int side = d > 0 ? +1 : -1;
  State& st = states_[track_id];
  if (st.side == 0 || st.side == side) {
    st.side = side;
    st.t_s = t_s;
    st.p = p;
    return false;
  }
  // Side changed: did the path go through the line segment (not past its ends)?
  const double d0 = cross2(ab, st.p - line_.a) / len;
  const double s = d0 / (d0 - d);
  const Eigen::Vector2d x = st.p + s * (p - st.p);
  const double u = (x - line_.a).dot(ab) / (len * len);
  const bool through = u >= 0.0 && u <= 1.0;
  const double t_cross = st.t_s + s * (t_s - st.t_s);
  const bool entry = st.side < 0 && side > 0;
  st.side = side;
  st.t_s = t_s;
  st.p = p;
  if (!through) return false;
  if (entry) ++entries_; else ++exits_;
  if (crossing) {
    crossing->t_s = t_cross;
    crossing->track_id = track_id;
    crossing->entry = entry;
    crossing->where_m = x;
  }
  return true;
}

AnalyticsOptions loadAnalyticsOptions(const std::string& path) {
  StrictMap m(loadYamlFile(path), path);
  AnalyticsOptions o;
  o.min_track_duration_s = m.get<double>("min_track_duration_s", o.min_track_duration_s);
  o.min_track_samples = m.get<int>("min_track_samples", o.min_track_samples);
  o.max_gap_s = m.get<double>("max_gap_s", o.max_gap_s);
  o.occupancy_step_s = m.get<double>("occupancy_step_s", o.occupancy_step_s);
  o.zone_exit_grace_s = m.get<double>("zone_exit_grace_s", o.zone_exit_grace_s);
  o.zone_min_visit_s = m.get<double>("zone_min_visit_s", o.zone_min_visit_s);
  o.line_hysteresis_m = m.get<double>("line_hysteresis_m", o.line_hysteresis_m);
  o.heatmap_cell_m = m.get<double>("heatmap_cell_m", o.heatmap_cell_m);
  o.heatmap_margin_m = m.get<double>("heatmap_margin_m", o.heatmap_margin_m);
  o.proximity_distance_m = m.get<double>("proximity_distance_m", o.proximity_distance_m);
  o.proximity_min_duration_s = m.get<double>("proximity_min_duration_s", o.proximity_min_duration_s);
  o.proximity_step_s = m.get<double>("proximity_step_s", o.proximity_step_s);
  o.proximity_merge_gap_s = m.get<double>("proximity_merge_gap_s", o.proximity_merge_gap_s);
  m.finish();
  try {
    checkOptions(o);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return o;
}

AnalyticsResult analyze(const site::Site& site, const TrackSet& tracks, const AnalyticsOptions& o) {
  checkOptions(o);
  AnalyticsResult r;
  std::vector<const Track*> kept;
  for (const auto& t : tracks.tracks) {
    if (static_cast<int>(t.samples.size()) < std::max(1, o.min_track_samples) ||
        t.duration() < o.min_track_duration_s) {
      ++r.tracks_ignored;
      continue;
    }
    kept.push_back(&t);
  }
  r.unique_visitors = static_cast<int>(kept.size());
  if (kept.empty()) {
    for (const auto& z : site.zones) r.zones.emplace_back().name = z.name;
    for (const auto& l : site.lines) r.lines.emplace_back().name = l.name;
  }
  r.t_begin_s = std::numeric_limits<double>::infinity();
  r.t_end_s = -std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> all_spans;
  double present_total = 0.0;
  for (const Track* t : kept) {
    r.visitor_ids.push_back(t->id);
    r.t_begin_s = std::min(r.t_begin_s, t->firstTime());
    r.t_end_s = std::max(r.t_end_s, t->lastTime());
    std::vector<Span> spans;
    for (const auto& [b, e] : spanIndices(*t, o.max_gap_s)) {
      spans.push_back({t->samples[b].t_s, t->samples[e].t_s});
      all_spans.emplace_back(spans.back().begin_s, spans.back().end_s);
      present_total += spans.back().end_s - spans.back().begin_s;
    }
    r.presence.push_back(std::move(spans));
  }
  if (kept.empty()) {
    r.t_begin_s = r.t_end_s = 0.0;
    r.heatmap.cell_m = o.heatmap_cell_m;
    return r;
  }
  r.visit_mean_s = present_total / static_cast<double>(kept.size());
  std::tie(r.max_concurrent, r.max_concurrent_t_s) = maxOverlap(all_spans);

  // Zones: visits per track, merged across short absences.
  for (const auto& zone : site.zones) {
    ZoneStats zs;
    zs.name = zone.name;
    for (const Track* t : kept) {
      std::vector<ZoneVisit> merged;
      for (const auto& v : zoneVisits(zone, *t, o.max_gap_s)) {
        if (!merged.empty() && v.enter_s - merged.back().exit_s < o.zone_exit_grace_s) {
          merged.back().exit_s = v.exit_s;
        } else {
          merged.push_back(v);
        }
      }
      for (const auto& v : merged)
        if (v.duration() >= o.zone_min_visit_s) zs.visits.push_back(v);
    }
    fillZoneStats(zs);
    r.zones.push_back(std::move(zs));
  }

  // Lines.
  for (const auto& line : site.lines) {
    LineCounter counter(line, o.line_hysteresis_m);
    LineStats ls;
    ls.name = line.name;
    for (const Track* t : kept) {
      for (const auto& s : t->samples) {
        LineCrossing c;
        if (counter.update(t->id, s.t_s, pos(s), &c)) ls.crossings.push_back(c);
      }
      counter.forget(t->id);
    }
    std::sort(ls.crossings.begin(), ls.crossings.end(),
              [](const LineCrossing& a, const LineCrossing& b) { return a.t_s < b.t_s; });
    ls.entries = counter.entries();
    ls.exits = counter.exits();
    r.lines.push_back(std::move(ls));
  }

  // Occupancy series on a regular grid.
  {
    const double step = o.occupancy_step_s;
    const int n = static_cast<int>(std::floor((r.t_end_s - r.t_begin_s) / step + 1e-9)) + 1;
    std::vector<int> diff(static_cast<std::size_t>(n) + 1, 0);
    for (const auto& [b, e] : all_spans) markSteps(diff, r.t_begin_s, step, b, e);
    std::vector<std::vector<int>> zdiff(site.zones.size(), std::vector<int>(static_cast<std::size_t>(n) + 1, 0));
    for (std::size_t z = 0; z < r.zones.size(); ++z)
      for (const auto& v : r.zones[z].visits) markSteps(zdiff[z], r.t_begin_s, step, v.enter_s, v.exit_s);
    int cur = 0;
    std::vector<int> zcur(site.zones.size(), 0);
    r.occupancy.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      OccupancySample s;
      s.t_s = r.t_begin_s + k * step;
      cur += diff[static_cast<std::size_t>(k)];
      s.people = cur;
      for (std::size_t z = 0; z < zcur.size(); ++z) {
        zcur[z] += zdiff[z][static_cast<std::size_t>(k)];
        s.per_zone.push_back(zcur[z]);
      }
      r.occupancy.push_back(std::move(s));
    }
  }

  // Heatmap over the site (zones, lines, sensors) and every kept sample.
  {
    double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
    double xmax = -xmin, ymax = -xmin;
    auto grow = [&](double x, double y) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    };
    for (const auto& z : site.zones)
      for (const auto& p : z.polygon) grow(p.x(), p.y());
    for (const auto& l : site.lines) {
      grow(l.a.x(), l.a.y());
      grow(l.b.x(), l.b.y());
    }
    for (const auto& s : site.sensors)
      if (s.pose) grow(s.pose->x, s.pose->y);
    for (const Track* t : kept)
      for (const auto& s : t->samples) grow(s.x_m, s.y_m);
    Heatmap& h = r.heatmap;
    h.cell_m = o.heatmap_cell_m;
    h.x0_m = std::floor((xmin - o.heatmap_margin_m) / h.cell_m) * h.cell_m;
    h.y0_m = std::floor((ymin - o.heatmap_margin_m) / h.cell_m) * h.cell_m;
    h.cols = std::max(1, static_cast<int>(std::ceil((xmax + o.heatmap_margin_m - h.x0_m) / h.cell_m)));
    h.rows = std::max(1, static_cast<int>(std::ceil((ymax + o.heatmap_margin_m - h.y0_m) / h.cell_m)));
    // Bound the grid (a stray sample far away must not allocate gigabytes).
    while (static_cast<int64_t>(h.cols) * h.rows > 4000000) {
      h.cell_m *= 2.0;
      h.cols = (h.cols + 1) / 2;
      h.rows = (h.rows + 1) / 2;
    }
    h.seconds.assign(static_cast<std::size_t>(h.rows) * static_cast<std::size_t>(h.cols), 0.0);
    auto add = [&](const TrackSample& s, double w) {
      const int c = static_cast<int>(std::floor((s.x_m - h.x0_m) / h.cell_m));
      const int rr = static_cast<int>(std::floor((s.y_m - h.y0_m) / h.cell_m));
      if (c >= 0 && c < h.cols && rr >= 0 && rr < h.rows) h.seconds[static_cast<std::size_t>(rr * h.cols + c)] += w;
    };
    for (const Track* t : kept) {
      for (const auto& [b, e] : spanIndices(*t, o.max_gap_s)) {
        for (std::size_t i = b; i < e; ++i) {
          const double dt = t->samples[i + 1].t_s - t->samples[i].t_s;
          add(t->samples[i], 0.5 * dt);
          add(t->samples[i + 1], 0.5 * dt);
        }
      }
    }
  }

  // Proximity: pairs compared on a regular time grid.
  if (kept.size() >= 2) {
    std::vector<const Track*> order = kept;
    std::sort(order.begin(), order.end(),
              [](const Track* a, const Track* b) { return a->firstTime() < b->firstTime(); });
    struct Active {
      const Track* t;
      std::size_t cursor;
    };
    struct Run {
      double start_s, last_s, min_d;
    };
    std::vector<Active> active;
    std::map<std::pair<int64_t, int64_t>, Run> runs;
    std::size_t next = 0;
    const double step = o.proximity_step_s;
    const double d2max = o.proximity_distance_m * o.proximity_distance_m;
    auto close = [&](const std::pair<int64_t, int64_t>& key, const Run& run) {
      if (run.last_s - run.start_s >= o.proximity_min_duration_s - 1e-9) {
        r.proximity.push_back({key.first, key.second, run.start_s, run.last_s, run.min_d});
      }
    };
    const long n = static_cast<long>(std::floor((r.t_end_s - r.t_begin_s) / step)) + 1;
    std::vector<std::pair<int64_t, Eigen::Vector2d>> here;
    for (long k = 0; k < n; ++k) {
      const double t = r.t_begin_s + static_cast<double>(k) * step;
      while (next < order.size() && order[next]->firstTime() <= t) active.push_back({order[next++], 0});
      active.erase(std::remove_if(active.begin(), active.end(), [&](const Active& a) { return a.t->lastTime() < t; }),
                   active.end());
      here.clear();
      for (auto& a : active) {
        Eigen::Vector2d p;
        if (positionAt(*a.t, t, o.max_gap_s, a.cursor, p)) here.emplace_back(a.t->id, p);
      }
      for (std::size_t i = 0; i < here.size(); ++i) {
        for (std::size_t j = i + 1; j < here.size(); ++j) {
          const double d2 = (here[i].second - here[j].second).squaredNorm();
          if (d2 > d2max) continue;
          const std::pair<int64_t, int64_t> key = std::minmax(here[i].first, here[j].first);
          const double d = std::sqrt(d2);
          auto it = runs.find(key);
          if (it == runs.end()) {
            runs.emplace(key, Run{t, t, d});
          } else {
            it->second.last_s = t;
            it->second.min_d = std::min(it->second.min_d, d);
          }
        }
      }
      for (auto it = runs.begin(); it != runs.end();) {
        if (t - it->second.last_s > o.proximity_merge_gap_s) {
          close(it->first, it->second);
          it = runs.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (const auto& [key, run] : runs) close(key, run);
    std::sort(r.proximity.begin(), r.proximity.end(), [](const ProximityEvent& a, const ProximityEvent& b) {
      return a.start_s != b.start_s ? a.start_s < b.start_s : a.id_a < b.id_a;
    });
  }
  return r;
}

}  // namespace laflector::analytics
