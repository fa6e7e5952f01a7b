#include "view/view.h"

#include <algorithm>
#include <iostream>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <opencv2/imgproc.hpp>

#include "analytics/live_counter.h"
#include "common/error.h"
#include "common/progress.h"
#include "common/time.h"
#include "sensors/scan_source.h"
#include "sensors/site_resolver.h"
#include "tracker_app/scan_history.h"
#include "tracker_app/tracker_pipeline.h"
#include "tracking/fixed_lag_smoother.h"

namespace laflector::view {
namespace {

using plot::Align;

const cv::Scalar kGrey(170, 170, 170);  // a sensor that is not delivering
const cv::Scalar kPlatformColor(150, 60, 20);  // the platform and its path (BGR: dark blue)

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

plot::Bounds viewBounds(const site::Site& site, const std::vector<const sensors::Scan*>& scans,
                        const std::vector<geometry::Pose2>& poses, const std::vector<Eigen::Vector2d>& points,
                        const ViewOptions& o) {
  plot::Bounds b = plot::siteBounds(site);
  for (const auto& p : points) b.grow(p.x(), p.y());
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const auto& scan = *scans[k];
    const auto& T = poses[k];
    b.grow(T.x, T.y);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!scan.isReturn(i) || scan.ranges_m[i] > o.view_range_m) continue;
      const Eigen::Vector2d p = T * scan.point(i);
      b.grow(p.x(), p.y());
    }
  }
  if (!b.any) b = plot::Bounds{-5, 5, -5, 5, true};
  b.pad(0.5);
  return b;
}

Recording loadRecording(const site::Site& site, const std::string& path, const analytics::TrackSet* tracks,
                        const ViewOptions& o) {
  Recording rec;
  sensors::SourceOptions so;
  so.quiet = true;
  so.topics = o.topics;
  auto source = sensors::openRecording(path, so);
  sensors::SiteResolver resolver(site, *source, o.topics);  // the rule every app shares
  // The tracker's people (laflector-tracker's defaults): the same options,
  // the warm-up pass over the whole recording (backgrounds and the evidence
  // grid learnt first), the same fixed-lag smoother over its output.
  tracker_app::PipelineOptions popt;
  popt.reorder_window_s = 0.5;
  tracker_app::TrackerPipeline pipe(site, popt);
  if (!pipe.referenceNote().empty()) std::cerr << "laflector-view: " << pipe.referenceNote() << "\n";
  const auto poses = site::sensorPoses(site);
  analytics::TrackSetBuilder builder;
  std::map<int64_t, double> last_seen_s;  // per track: when a detection last fed it
  std::map<int64_t, std::vector<double>> unpublished_s;  // per track: when it was coasting (not published)
  auto emit = [&](int64_t stamp_ns, int64_t, const std::vector<tracking::TrackView>& tracks) {
    for (const auto& t : tracks) {
      if (!tracking::isPublished(t.state)) {  // coasting: no return, not hidden: nobody
        unpublished_s[t.id].push_back(nsToSeconds(stamp_ns));
        continue;
      }
      last_seen_s[t.id] = nsToSeconds(t.last_seen_ns);
      analytics::TrackSample s;
      s.occluded = t.state == tracking::TrackState::kOccluded;
      s.t_s = nsToSeconds(stamp_ns);
      s.x_m = t.x(0);
      s.y_m = t.x(1);
      s.vx_mps = t.x(2);
      s.vy_mps = t.x(3);
      builder.add(t.id, s);
    }
  };
  tracking::FixedLagSmoother smoother(popt.tracker.smoothing, popt.tracker.motion, emit);
  // Hidden rows judged against the scans of their time, as laflector-tracker does.
  tracker_app::ScanHistory history(poses, popt.visibility, 2.0 * popt.tracker.smoothing.lag_s + 1.0);
  smoother.setHiddenCheck([&](int64_t t, const Eigen::Vector2d& p) { return history.seenThrough(t, p); });
  pipe.on_update = [&](const tracker_app::UpdateEvent& ev) {
    history.add(tracker_app::ScanHistory::of(ev));
    smoother.push(ev.stamp_ns, ev.update_seq, *ev.tracks);
  };
  Progress progress("reading " + std::filesystem::path(path).filename().string(), 1000, o.progress);
  sensors::Scan scan;
  while (source->next(scan)) {
    rec.sensor.push_back(resolver.sensorFor(scan));
    rec.scans.push_back(scan);
    const double f = source->progress();
    if (f >= 0) progress.update(static_cast<int64_t>(f * 500));
  }
  if (popt.detector.use_background)
    for (std::size_t k = 0; k < rec.scans.size(); ++k)
      if (rec.sensor[k] >= 0) pipe.warmUp(rec.sensor[k], rec.scans[k]);
  for (std::size_t k = 0; k < rec.scans.size(); ++k) {
    const int s = rec.sensor[k];
    std::vector<Eigen::Vector2d> moving;
    if (s >= 0) {
      pipe.addScan(s, rec.scans[k]);
      if (const auto* det = pipe.detector(s)) {
        const auto& T = poses[static_cast<std::size_t>(s)];
        for (const auto& p : det->movingPoints()) moving.push_back(T * p);
      }
    }
    rec.moving.push_back(std::move(moving));
    progress.update(500 + static_cast<int64_t>(500 * (k + 1) / rec.scans.size()));
  }
  pipe.flush();
  smoother.flush();
  progress.finish();
  if (rec.scans.empty()) throw InputError(path + ": no scans");
  // Time order for drawing, sensor and moving points kept aligned with the
  // scans (sources yield time order already; this only matters for odd inputs).
  std::vector<std::size_t> order(rec.scans.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rec.scans[a].stamp_ns < rec.scans[b].stamp_ns;
  });
  if (!std::is_sorted(order.begin(), order.end())) {
    Recording sorted;
    for (std::size_t k : order) {
      sorted.scans.push_back(std::move(rec.scans[k]));
      sorted.sensor.push_back(rec.sensor[k]);
      sorted.moving.push_back(std::move(rec.moving[k]));
    }
    rec.scans = std::move(sorted.scans);
    rec.sensor = std::move(sorted.sensor);
    rec.moving = std::move(sorted.moving);
  }
  bool known = false;
  for (int s : rec.sensor) known |= s >= 0;
  if (!known) {
    throw InputError(path + ": no scan topic of the recording matches a sensor of " + site.source_path +
                     " (scan topics: " + resolver.describeTopics() + ")");
  }
  rec.t_begin_s = nsToSeconds(rec.scans.front().stamp_ns);
  rec.t_end_s = nsToSeconds(rec.scans.back().stamp_ns);
  if (tracks) {
    rec.tracks = *tracks;
  } else {
    rec.tracks = builder.build();
    rec.tracks_computed = true;
    // A track's last rows after it was last seen, not hidden, are the
    // tracker's coasting before it gives up (the person left the view):
    // nobody is drawn there.
    for (auto& tr : rec.tracks.tracks) {
      const auto it = last_seen_s.find(tr.id);
      if (it == last_seen_s.end()) continue;
      while (tr.samples.size() > 1 && !tr.samples.back().occluded && tr.samples.back().t_s > it->second + 1e-6)
        tr.samples.pop_back();
    }
    // Nor where the tracker stopped publishing a track for a while (in clear
    // view, unseen) before it was seen again: a sample is drawn no later
    // than the first such update after it.
    for (auto& tr : rec.tracks.tracks) {
      const auto it = unpublished_s.find(tr.id);
      if (it == unpublished_s.end()) continue;
      const std::vector<double>& u = it->second;  // time order
      for (auto& s : tr.samples) {
        const auto next = std::upper_bound(u.begin(), u.end(), s.t_s);
        if (next != u.end()) s.not_after_s = *next;
      }
    }
  }
  return rec;
}

ViewOptions drawingOptions(const Recording& rec, const ViewOptions& o) {
  ViewOptions d = o;
  if (rec.tracks_computed) {
    // One sample per tracker update: a gap is a track not published (coasting
    // unseen, in clear view), not a sparse CSV.
    d.max_gap_s = std::min(d.max_gap_s, kComputedMaxGapS);
    d.hold_s = std::min(d.hold_s, kComputedHoldS);
  }
  return d;
}

std::vector<TrackAt> tracksAt(const analytics::TrackSet& tracks, double t, const ViewOptions& o) {
  std::vector<TrackAt> out;
  for (const auto& tr : tracks.tracks) {
    const auto& s = tr.samples;
    if (s.empty() || t < s.front().t_s || t > s.back().t_s + o.hold_s) continue;
    // Last sample at or before t.
    auto it = std::upper_bound(s.begin(), s.end(), t,
                               [](double v, const analytics::TrackSample& x) { return v < x.t_s; });
    const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
    if (t > s[i].not_after_s) continue;  // the tracker published nobody here then
    TrackAt a;
    a.id = tr.id;
    if (i + 1 < s.size() && s[i + 1].t_s - s[i].t_s <= o.max_gap_s) {
      const double f = (t - s[i].t_s) / (s[i + 1].t_s - s[i].t_s);
      a.p = Eigen::Vector2d(s[i].x_m + f * (s[i + 1].x_m - s[i].x_m), s[i].y_m + f * (s[i + 1].y_m - s[i].y_m));
    } else if (t - s[i].t_s <= o.hold_s) {
      a.p = Eigen::Vector2d(s[i].x_m, s[i].y_m);
    } else {
      continue;
    }
    a.v = Eigen::Vector2d(s[i].vx_mps, s[i].vy_mps);
    a.occluded = s[i].occluded;
    if (!tracks.has_velocity && i > 0) {
      const double dt = s[i].t_s - s[i - 1].t_s;
      if (dt > 0 && dt <= o.max_gap_s)
        a.v = Eigen::Vector2d(s[i].x_m - s[i - 1].x_m, s[i].y_m - s[i - 1].y_m) / dt;
    }
    if (o.trails) {
      for (std::size_t k = i + 1; k-- > 0;) {
        if (s[k].t_s < t - o.trail_s) break;
        if (k < i && s[k + 1].t_s - s[k].t_s > o.max_gap_s) break;
        a.trail.emplace_back(s[k].x_m, s[k].y_m);
      }
      std::reverse(a.trail.begin(), a.trail.end());
      a.trail.push_back(a.p);
    }
    out.push_back(std::move(a));
  }
  return out;
}

struct Renderer::Impl {
  const site::Site site;
  const Recording* rec = nullptr;  // log mode only
  ViewOptions opt;
  std::vector<geometry::Pose2> poses;
  plot::Bounds bounds;
  std::unique_ptr<plot::MapView> view;
  cv::Mat base;  // grid + site outline + fields of view
  cv::Rect map_area, panel;
  std::vector<double> fov_rad, range_m;  // per site sensor
  std::unique_ptr<analytics::LiveCounter> counter;  // log mode
  double counter_t = -1e300;

  Impl(const site::Site& s, const Recording* r, const plot::Bounds& b, const ViewOptions& o)
      : site(s), rec(r), opt(o), bounds(b) {
    poses = site::sensorPoses(site);
    const int panel_w = std::max(240, opt.width_px / 4);
    panel = cv::Rect(opt.width_px - panel_w, 0, panel_w, opt.height_px);
    map_area = cv::Rect(56, 30, opt.width_px - panel_w - 56 - 16, opt.height_px - 30 - 62);
    view = std::make_unique<plot::MapView>(bounds, map_area);
    fov_rad.assign(site.sensors.size(), 0.0);
    range_m.assign(site.sensors.size(), 0.0);
    if (rec) {
      for (std::size_t k = 0; k < rec->scans.size(); ++k) {
        const int i = rec->sensor[k];
        if (i < 0 || fov_rad[static_cast<std::size_t>(i)] != 0.0) continue;
        fov_rad[static_cast<std::size_t>(i)] = std::abs(rec->scans[k].fovRad());
        range_m[static_cast<std::size_t>(i)] = std::min<double>(rec->scans[k].range_max_m, opt.view_range_m);
      }
    }
    buildBase();
    counter = std::make_unique<analytics::LiveCounter>(site);
  }

  void buildBase() {
    base = cv::Mat(opt.height_px, opt.width_px, CV_8UC3, cv::Scalar(250, 250, 250));
    view->drawGrid(base);
    if (opt.fov) {
      for (std::size_t i = 0; i < site.sensors.size(); ++i) {
        if (fov_rad[i] <= 0.0) continue;
        // Fan from the first to the last beam (the scan's angle_min is
        // centred by symmetry in the common case; draw around the heading).
        const auto& T = poses[i];
        std::vector<cv::Point> fan{view->toPxi(T.x, T.y)};
        const int n = 60;
        for (int k = 0; k <= n; ++k) {
          const double a = T.yaw - fov_rad[i] / 2 + fov_rad[i] * k / n;
          fan.push_back(view->toPxi(T.x + range_m[i] * std::cos(a), T.y + range_m[i] * std::sin(a)));
        }
        cv::Mat tint = base.clone();
        cv::fillPoly(tint, std::vector<std::vector<cv::Point>>{fan}, sensorColor(static_cast<int>(i)), cv::LINE_AA);
        cv::Mat roi = base(map_area);
        plot::blend(roi, tint(map_area), 0.07);
      }
    }
    plot::SiteStyle st;
    st.font_px = 13;
    st.zone_fill = false;  // outlines only: points and tracks stay readable
    plot::drawSite(base, *view, site, st);
    cv::rectangle(base, panel, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::line(base, {panel.x, 0}, {panel.x, panel.height}, cv::Scalar(210, 210, 210), 1);
  }

  /// Index of the newest scan of each sensor at or before t (within 0.5 s).
  std::vector<std::size_t> latestScans(double t) const {
    std::vector<std::size_t> out;
    const int64_t t_ns = secondsToNs(t);
    auto it = std::upper_bound(rec->scans.begin(), rec->scans.end(), t_ns,
                               [](int64_t v, const sensors::Scan& s) { return v < s.stamp_ns; });
    std::vector<char> seen(site.sensors.size(), 0);
    for (std::size_t k = static_cast<std::size_t>(it - rec->scans.begin()); k-- > 0;) {
      if (t_ns - rec->scans[k].stamp_ns > secondsToNs(0.5)) break;
      const int i = rec->sensor[k];
      if (i < 0 || seen[static_cast<std::size_t>(i)]) continue;
      seen[static_cast<std::size_t>(i)] = 1;
      out.push_back(k);
    }
    return out;
  }

  /// Log mode: the frame of the recording at t.
  cv::Mat render(double t) {
    Frame f;
    const auto scans = latestScans(t);
    f.sensor_state.assign(site.sensors.size(), "no scan");
    for (std::size_t k : scans) {
      f.scans.push_back({rec->sensor[k], &rec->scans[k], false});
      f.sensor_state[static_cast<std::size_t>(rec->sensor[k])].clear();
      f.moving.insert(f.moving.end(), rec->moving[k].begin(), rec->moving[k].end());
    }
    f.tracks = tracksAt(rec->tracks, t, drawingOptions(*rec, opt));
    // Counts: line crossings accumulate in time order; seeking back restarts.
    if (t < counter_t) counter = std::make_unique<analytics::LiveCounter>(site);
    counter_t = t;
    std::vector<analytics::LivePerson> people;
    for (const auto& a : f.tracks) people.push_back({a.id, a.p.x(), a.p.y()});
    f.counts = counter->update(t, people);
    f.time_text = fmt("t = %.1f s", t - rec->t_begin_s) + fmt(" / %.1f s", rec->t_end_s - rec->t_begin_s);
    f.progress = rec->t_end_s > rec->t_begin_s ? (t - rec->t_begin_s) / (rec->t_end_s - rec->t_begin_s) : 1.0;
    f.tracks_source = rec->tracks_computed ? "tracks: laflector tracker" : "tracks: from CSV";
    return draw(f);
  }

  cv::Mat draw(const Frame& f) {
    cv::Mat img = base.clone();
    const double ppm = view->pxPerMetre();
    if (f.platform_path.size() > 1) {
      std::vector<cv::Point> pts;
      for (const auto& q : f.platform_path) pts.push_back(view->toPxi(q));
      cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, false, kPlatformColor, 2, cv::LINE_AA);
    }
    if (f.platform) {
      // The platform: a triangle 0.5 m long along its heading.
      const geometry::Pose2& P = *f.platform;
      const std::vector<cv::Point> tri = {view->toPxi(P * Eigen::Vector2d(0.3, 0.0)), view->toPxi(P * Eigen::Vector2d(-0.2, 0.18)),
                                          view->toPxi(P * Eigen::Vector2d(-0.2, -0.18))};
      cv::fillConvexPoly(img, tri, kPlatformColor, cv::LINE_AA);
    }
    if (opt.raw_points) {
      for (const auto& s : f.scans) {
        const auto& scan = *s.scan;
        // On a platform the site's sensor poses are mounts on it.
        const geometry::Pose2 T = f.platform && site.platform ? *f.platform * poses[static_cast<std::size_t>(s.sensor)]
                                                             : poses[static_cast<std::size_t>(s.sensor)];
        const cv::Scalar c = s.grey ? kGrey : sensorColor(s.sensor);
        for (std::size_t b = 0; b < scan.size(); ++b) {
          if (!scan.isReturn(b)) continue;
          const cv::Point p = view->toPxi(T * scan.point(b));
          if (p.inside(map_area)) cv::circle(img, p, 1, c, cv::FILLED, cv::LINE_AA);
        }
      }
    }
    if (opt.moving_points) {
      for (const auto& q : f.moving) {
        const cv::Point p = view->toPxi(q);
        if (p.inside(map_area)) {
          cv::circle(img, p, 3, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
          cv::circle(img, p, 2, cv::Scalar(0, 220, 255), cv::FILLED, cv::LINE_AA);
        }
      }
    }
    for (const auto& a : f.tracks) {
      const cv::Scalar c = plot::trackColor(a.id);
      if (opt.trails && a.trail.size() > 1) {
        std::vector<cv::Point> pts;
        for (const auto& q : a.trail) pts.push_back(view->toPxi(q));
        cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, false, c, 2, cv::LINE_AA);
        if (opt.waypoints)
          for (const auto& p : pts) cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      }
      const cv::Point p = view->toPxi(a.p);
      const int r = std::max(6, static_cast<int>(std::lround(0.22 * ppm)));
      if (a.occluded) {
        // Hidden behind furniture or someone: a ring where the tracker predicts them.
        cv::circle(img, p, r, c, 2, cv::LINE_AA);
        cv::circle(img, p, std::max(2, r / 3), c, cv::FILLED, cv::LINE_AA);
      } else {
        cv::circle(img, p, r, c, cv::FILLED, cv::LINE_AA);
        cv::circle(img, p, r, c * 0.6, 2, cv::LINE_AA);
      }
      if (a.v.norm() > 0.05) {
        // Where the person will be in one second.
        const cv::Point q = view->toPxi(a.p + a.v);
        cv::arrowedLine(img, p, q, cv::Scalar(40, 40, 40), 2, cv::LINE_AA, 0, 0.25);
      }
      plot::putLabel(img, std::to_string(a.id), {p.x + r + 3, p.y - r}, 14, c * 0.7, plot::kPaper);
    }
    drawPanel(img, f);
    return img;
  }

  void drawPanel(cv::Mat& img, const Frame& f) {
    const auto& c = f.counts;
    const int x = panel.x + 16;
    int y = 34;
    plot::putText(img, site.name.empty() ? "LaFlector" : site.name, {x, y}, 20, plot::kInk, Align::kLeft, true);
    y += 24;
    plot::putText(img, f.time_text, {x, y}, 14, plot::kMuted);
    for (const auto& line : f.status_lines) {
      y += 18;
      plot::putText(img, line, {x, y}, 12, plot::kMuted);
    }
    y += 40;
    plot::putText(img, std::to_string(c.people_total), {x, y}, 36, cv::Scalar(122, 80, 20), Align::kLeft, true);
    plot::putText(img, c.people_total == 1 ? "person" : "people", {x + 16 + 22 * static_cast<int>(std::to_string(c.people_total).size()), y}, 16, plot::kInk);
    y += 30;
    for (std::size_t z = 0; z < site.zones.size() && z < c.zone_counts.size() && y < img.rows - 120; ++z) {
      cv::rectangle(img, {x, y - 11}, {x + 12, y + 1}, plot::palette(static_cast<int>(z) + 1), cv::FILLED);
      plot::putText(img, site.zones[z].name, {x + 20, y}, 14, plot::kInk);
      plot::putText(img, std::to_string(c.zone_counts[z]), {panel.x + panel.width - 16, y}, 14, plot::kInk,
                    Align::kRight, true);
      y += 22;
    }
    if (!site.lines.empty()) y += 8;
    for (std::size_t l = 0; l < site.lines.size() && l < c.line_entries.size() && l < c.line_exits.size() &&
                            y < img.rows - 100;
         ++l) {
      plot::putText(img, site.lines[l].name, {x, y}, 14, plot::kInk);
      plot::putText(img, "in " + std::to_string(c.line_entries[l]) + "  out " + std::to_string(c.line_exits[l]),
                    {panel.x + panel.width - 16, y}, 14, plot::kInk, Align::kRight);
      y += 22;
    }
    // Legend: sensors (with their state), moving points, tracks.
    y = std::max(y + 16, img.rows - 40 - 22 * static_cast<int>(site.sensors.size() + 2));
    for (std::size_t i = 0; i < site.sensors.size() && y < img.rows - 50; ++i) {
      const std::string state = i < f.sensor_state.size() ? f.sensor_state[i] : std::string();
      cv::circle(img, {x + 5, y - 5}, 4, state.empty() ? sensorColor(static_cast<int>(i)) : kGrey, cv::FILLED,
                 cv::LINE_AA);
      plot::putText(img, site.sensors[i].name + (state.empty() ? "" : " (" + state + ")"), {x + 16, y}, 13,
                    plot::kMuted);
      y += 20;
    }
    cv::circle(img, {x + 5, y - 5}, 3, cv::Scalar(0, 220, 255), cv::FILLED, cv::LINE_AA);
    plot::putText(img, "moving points", {x + 16, y}, 13, plot::kMuted);
    y += 20;
    plot::putText(img, f.tracks_source, {x, y}, 13, plot::kMuted);
    if (f.progress >= 0) {
      // Time bar along the bottom of the map.
      const int by = img.rows - 10, bx0 = map_area.x, bx1 = map_area.x + map_area.width;
      cv::line(img, {bx0, by}, {bx1, by}, cv::Scalar(220, 220, 220), 4);
      cv::line(img, {bx0, by}, {bx0 + static_cast<int>(std::clamp(f.progress, 0.0, 1.0) * (bx1 - bx0)), by},
               cv::Scalar(122, 80, 20), 4);
    }
  }
};

cv::Scalar Renderer::sensorColor(int i) {
  // Blue-ish family for sensors, distinct from the zone palette order.
  static const cv::Scalar c[] = {cv::Scalar(200, 120, 40), cv::Scalar(60, 160, 60), cv::Scalar(180, 80, 160),
                                 cv::Scalar(40, 140, 200), cv::Scalar(150, 150, 40), cv::Scalar(90, 90, 200)};
  return c[((i % 6) + 6) % 6];
}

cv::Scalar Renderer::staleColor() { return kGrey; }

Renderer::Renderer(const site::Site& site, const Recording& rec, const ViewOptions& options) {
  std::vector<const sensors::Scan*> scans;
  std::vector<geometry::Pose2> poses;
  const auto site_poses = site::sensorPoses(site);
  // The returns of the first seconds widen the view.
  for (std::size_t k = 0; k < rec.scans.size(); ++k) {
    if (nsToSeconds(rec.scans[k].stamp_ns) > rec.t_begin_s + 3.0) break;
    if (rec.sensor[k] < 0) continue;
    scans.push_back(&rec.scans[k]);
    poses.push_back(site_poses[static_cast<std::size_t>(rec.sensor[k])]);
  }
  std::vector<Eigen::Vector2d> points;
  for (const auto& t : rec.tracks.tracks)
    for (const auto& s : t.samples) points.emplace_back(s.x_m, s.y_m);
  impl_ = std::make_unique<Impl>(site, &rec, viewBounds(site, scans, poses, points, options), options);
}
Renderer::Renderer(const site::Site& site, const plot::Bounds& bounds, const ViewOptions& options)
    : impl_(std::make_unique<Impl>(site, nullptr, bounds, options)) {}
cv::Mat Renderer::draw(const Frame& frame) { return impl_->draw(frame); }
void Renderer::setSensorView(int sensor, double fov_rad, double range_m) {
  setSensorViews({{sensor, fov_rad, range_m}});
}
void Renderer::setSensorViews(const std::vector<SensorView>& views) {
  bool changed = false;
  for (const auto& v : views) {
    const auto i = static_cast<std::size_t>(v.sensor);
    if (i >= impl_->fov_rad.size()) continue;
    impl_->fov_rad[i] = std::abs(v.fov_rad);
    impl_->range_m[i] = std::min(v.range_m, impl_->opt.view_range_m);
    changed = true;
  }
  if (changed) impl_->buildBase();
}
bool Renderer::hasSensorView(int sensor) const {
  const auto i = static_cast<std::size_t>(sensor);
  return i < impl_->fov_rad.size() && impl_->fov_rad[i] > 0.0;
}
Renderer::~Renderer() = default;
cv::Mat Renderer::render(double t_s) {
  if (!impl_->rec) throw ConfigError("Renderer::render(t) needs a recording; live frames go through draw()");
  return impl_->render(t_s);
}
cv::Point Renderer::toPixel(const Eigen::Vector2d& p) const { return impl_->view->toPxi(p); }
const plot::MapView& Renderer::mapView() const { return *impl_->view; }
ViewOptions& Renderer::options() { return impl_->opt; }

}  // namespace laflector::view
