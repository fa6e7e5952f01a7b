#include "tracker_app/offline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/progress.h"
#include "common/time.h"
#include "platform/motion_watch.h"
#include "platform/platform_poses.h"
#include "sensors/site_resolver.h"
#include "tracker_app/bump_guard.h"
#include "tracker_app/recalibrated_site.h"
#include "tracker_app/track_output.h"
#include "tracking/fixed_lag_smoother.h"

namespace laflector::tracker_app {

namespace {

constexpr double kStaticMarginM = 0.12;

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
      continue;
    }
    o += c;
  }
  return o;
}

// Beam of `scan geometry` towards sensor-frame point p; -1 outside.
int beamTowards(const mapping::BackgroundModel& bg, const Eigen::Vector2d& p) {
  if (bg.beams() < 2 || bg.angleIncrementRad() == 0.0f) return -1;
  const double a = std::atan2(p.y(), p.x());
  for (double k : {0.0, 2.0 * geometry::kPi, -2.0 * geometry::kPi}) {
    const double f = (a + k - bg.angleMinRad()) / bg.angleIncrementRad();
    if (f >= -0.5 && f <= static_cast<double>(bg.beams()) - 0.5) return static_cast<int>(std::lround(f));
  }
  return -1;
}

struct ConfirmedRow {
  int64_t stamp_ns;
  int64_t id;
  Eigen::Vector2d p;
};

// Whether a confirmed row sits on a learnt background surface (within
// kStaticMarginM along a sensor's beam; the measure before the evidence grid).
bool onBackgroundSurface(const TrackerPipeline& pipe, const std::vector<geometry::Pose2>& poses,
                         const Eigen::Vector2d& p_site) {
  for (std::size_t s = 0; s < poses.size(); ++s) {
    const auto* det = pipe.detector(static_cast<int>(s));
    const auto* bg = det ? det->background() : nullptr;
    if (!bg) continue;
    const Eigen::Vector2d p = poses[s].inverse() * p_site;
    const int b = beamTowards(*bg, p);
    if (b < 0) continue;
    const double rng = p.norm();
    for (int k = std::max(0, b - 1); k <= std::min(static_cast<int>(bg->beams()) - 1, b + 1); ++k)
      for (float bgr : bg->backgroundRanges(static_cast<std::size_t>(k)))
        if (std::isfinite(bgr) && std::abs(rng - bgr) < kStaticMarginM) return true;
  }
  return false;
}

struct Stay {
  double s = 0;
  int64_t track = -1;
  double from_s = 0;
  Eigen::Vector2d at{0, 0};
};

// Longest continuous stay of one confirmed track where `on` holds.
template <typename On>
Stay longestStay(const std::vector<ConfirmedRow>& rows, On&& on) {
  Stay best;
  std::map<int64_t, std::pair<int64_t, int64_t>> run;  // id -> (start, last) of the current run
  for (const auto& row : rows) {
    auto it = run.find(row.id);
    if (!on(row.p)) {
      if (it != run.end()) run.erase(it);
      continue;
    }
    if (it == run.end()) it = run.emplace(row.id, std::make_pair(row.stamp_ns, row.stamp_ns)).first;
    it->second.second = row.stamp_ns;
    const double d = nsToSeconds(it->second.second - it->second.first);
    if (d > best.s) best = {d, row.id, nsToSeconds(it->second.first), row.p};
  }
  return best;
}

// Static structure is what the site's evidence grid holds as static (by the
// end of the run); the stay on learnt background surfaces is kept beside it.
void staticStructureCheck(const TrackerPipeline& pipe, const mapping::EvidenceGrid& grid,
                          const std::vector<ConfirmedRow>& rows, OfflineResult& r) {
  const Stay st = longestStay(rows, [&](const Eigen::Vector2d& p) { return grid.isStatic(p); });
  r.max_on_static_s = st.s;
  r.max_on_static_track = st.track;
  r.max_on_static_from_s = st.from_s;
  r.max_on_static_at_m = st.at;
  const auto poses = site::sensorPoses(pipe.site());
  r.max_on_background_s =
      longestStay(rows, [&](const Eigen::Vector2d& p) { return onBackgroundSurface(pipe, poses, p); }).s;
  r.evidence_static_cells = grid.staticCells();
}

}  // namespace

PipelineOptions loadPipelineOptions(const OfflineOptions& o) {
  PipelineOptions p;
  if (!o.options_path.empty()) p.tracker = tracking::loadTrackerOptions(o.options_path);
  if (!o.detector_options_path.empty()) p.detector = detection::DetectorOptions::fromYaml(o.detector_options_path);
  if (!o.model.empty()) p.tracker.motion.model = tracking::parseMotionModel(o.model, "--model");
  if (!(o.reorder_window_s >= 0.0)) throw ConfigError("--reorder-window must be >= 0");
  p.reorder_window_s = o.reorder_window_s;
  p.background_dir = o.background_dir;
  p.reference_dir = o.reference_dir;
  p.use_reference = o.use_reference;
  if (!o.bump_options_path.empty()) p.bump = calibration::BumpWatchOptions::fromYaml(o.bump_options_path);
  if (o.auto_recalibrate) p.bump.auto_recalibrate = true;
  p.bump_reference_dir = o.bump_reference_dir;
  p.bump_check = o.bump_check;
  return p;
}

OfflineResult runOffline(const site::Site& site, const SourceFactory& open, const OfflineOptions& o,
                         const sensors::OdometryLog* odometry) {
  const auto wall0 = std::chrono::steady_clock::now();
  PipelineOptions popt = loadPipelineOptions(o);
  // A platform: each scan's sensor pose = platform pose at its stamp * mount.
  const sensors::OdometryLog no_odometry;
  const sensors::OdometryLog& odo = odometry ? *odometry : no_odometry;
  std::vector<std::string> mount_notes;
  std::vector<geometry::Pose2> mounts;
  if (site.platform) {
    mounts = platform::resolveMounts(site, odo, &mount_notes);
    popt.moving_platform = site.platform->moves();
  } else if (!o.platform_poses_csv.empty()) {
    throw ConfigError("--platform-poses-csv: the site declares no platform (site key 'platform:')");
  }
  auto newPoser = [&]() -> std::unique_ptr<platform::PlatformPoser> {
    if (!site.platform) return nullptr;
    return std::make_unique<platform::PlatformPoser>(mounts, platform::makeRecordingProvider(site, odo));
  };
  std::unique_ptr<platform::PlatformPoser> poser = newPoser();
  // A static site: is one of its sensors moving? Its scans are then left
  // out (no tracks from it) and it is said once.
  std::vector<platform::MotionWatch> watches(site.platform ? 0 : site.sensors.size());
  std::vector<std::string> moving(site.sensors.size());
  auto isMoving = [&](int s, const sensors::Scan& scan) {
    if (watches.empty()) return false;
    if (!moving[s].empty()) return true;
    if (!watches[s].add(scan)) return false;
    moving[s] = platform::movingSensorMessage(site.sensors[s].name, watches[s]);
    std::cerr << "laflector-tracker: " << moving[s] << "\n";
    return true;
  };
  std::unique_ptr<platform::PlatformPosesCsv> poses_csv;
  if (!o.platform_poses_csv.empty()) poses_csv = std::make_unique<platform::PlatformPosesCsv>(o.platform_poses_csv);
  TrackerPipeline pipe(site, popt);
  OfflineResult r;
  r.platform_notes = mount_notes;
  if (poser) r.platform_source = poser->provider().describe();
  if (!o.quiet)
    for (const auto& n : mount_notes) std::cerr << "laflector-tracker: " << n << "\n";
  r.reference = pipe.referenceSource();
  if (!o.quiet && !pipe.referenceNote().empty()) std::cerr << "laflector-tracker: " << pipe.referenceNote() << "\n";
  std::unique_ptr<TracksCsvWriter> csv;
  if (!o.tracks_csv.empty()) csv = std::make_unique<TracksCsvWriter>(o.tracks_csv, o.include_coasting);
  std::unique_ptr<TracksLogWriter> lcmlog;
  if (!o.tracks_lcmlog.empty()) lcmlog = std::make_unique<TracksLogWriter>(o.tracks_lcmlog);
  std::vector<ConfirmedRow> confirmed_rows;
  // What the outputs get: every update, smoothed (default) or as tracked.
  auto emit = [&](int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks) {
    if (csv) csv->write(stamp_ns, tracks, site);
    if (lcmlog) lcmlog->write(stamp_ns, update_seq, tracks, site);
    int64_t confirmed = 0;
    for (const auto& t : tracks) {
      if (!tracking::isPublished(t.state)) continue;
      r.track_rows.push_back({nsToSeconds(stamp_ns), t.id, t.x(0), t.x(1), t.x(2), t.x(3)});
      if (t.state == tracking::TrackState::kOccluded) {
        ++r.occluded_rows;
        continue;  // a prediction: neither counted as seen nor checked against static structure
      }
      ++confirmed;
      confirmed_rows.push_back({stamp_ns, t.id, t.x.head<2>()});
    }
    r.max_concurrent = std::max(r.max_concurrent, confirmed);
  };
  std::unique_ptr<tracking::FixedLagSmoother> smoother;
  if (o.smooth) smoother = std::make_unique<tracking::FixedLagSmoother>(popt.tracker.smoothing, popt.tracker.motion, emit);
  pipe.on_update = [&](const UpdateEvent& ev) {
    if (smoother) smoother->push(ev.stamp_ns, ev.update_seq, *ev.tracks);
    else emit(ev.stamp_ns, ev.update_seq, *ev.tracks);
  };
  pipe.on_bump = [&](const calibration::BumpEvent& e) {
    onBumpEvent(pipe, e, o.recalibrated_out, o.quiet);
  };

  // Scans to sensors: the rule every app shares (sensors/site_resolver.h; a
  // one-sensor site takes the recording's scan topic whatever it is called).
  std::unique_ptr<sensors::ScanSource> source = open();
  sensors::SiteResolver resolver(site, *source, o.topics);
  if (!resolver.note().empty() && !o.quiet) std::cerr << "laflector-tracker: " << resolver.note() << "\n";
  auto sensorOf = [&](const sensors::Scan& scan) { return resolver.sensorFor(scan); };
  // Static structure is measured against the evidence grid: the pipeline's,
  // or (evidence off for tracking) one kept here from the same scans.
  std::unique_ptr<mapping::EvidenceGrid> own_grid;
  if (!pipe.evidence()) {
    mapping::EvidenceGridOptions eo = popt.detector.evidence;
    eo.enabled = true;
    own_grid = std::make_unique<mapping::EvidenceGrid>(eo);
  }
  const auto poses = site::sensorPoses(site);
  auto measureScan = [&](int s, const sensors::Scan& sc) {
    if (!own_grid || !sensors::checkScan(sc).empty()) return;
    const auto* det = pipe.detector(s);
    own_grid->insertScan(s, sc, site.platform ? pipe.site().sensors[s].poseOrIdentity() : poses[s],
                         det ? det->background() : nullptr);
  };
  sensors::Scan scan;
  // Warm-up pass: backgrounds from the start of the recording.
  if (o.warmup_s > 0.0 && popt.detector.use_background) {
    bool first = true;
    int64_t t0 = 0;
    while (source->next(scan)) {
      if (first) t0 = scan.stamp_ns;
      first = false;
      if (std::isfinite(o.warmup_s) && scan.stamp_ns - t0 > secondsToNs(o.warmup_s)) break;
      const int s = sensorOf(scan);
      if (s >= 0 && !isMoving(s, scan)) {
        if (poser) {
          const auto T = poser->place(s, scan);
          if (!T) continue;
          pipe.setSensorPose(s, *T);
        }
        pipe.warmUp(s, scan);
        measureScan(s, scan);
      }
    }
    source = open();
    poser = newPoser();  // the tracking pass reads the scans again from the start
    for (auto& w : watches) w = platform::MotionWatch();  // (verdicts in `moving` stay)
  }
  std::vector<std::string> fed_topic(site.sensors.size());
  Progress progress("laflector-tracker", 1000, o.progress && !o.quiet);
  int64_t first_ns = 0, last_ns = 0;
  bool any = false;
  SkipCounter topic_skips("laflector-tracker", o.quiet ? 0 : 3);
  while (source->next(scan)) {
    const int s = sensorOf(scan);
    if (s < 0) {
      topic_skips.skip("topic not in the site", scan.topic);
      continue;
    }
    if (isMoving(s, scan)) {
      topic_skips.skip("scan of a moving sensor (static site)", site.sensors[s].name);
      continue;
    }
    if (poser) {
      const auto T = poser->place(s, scan);
      if (!T) {
        topic_skips.skip("no platform pose at the scan's stamp", scan.topic + " at " + std::to_string(scan.stamp_ns) + " ns");
        continue;
      }
      pipe.setSensorPose(s, *T);
      if (poses_csv) poses_csv->write(scan.stamp_ns, poser->last().T_site_platform);
    }
    if (fed_topic[s].empty()) fed_topic[s] = scan.topic;
    if (!any) first_ns = scan.stamp_ns;
    any = true;
    first_ns = std::min(first_ns, scan.stamp_ns);
    last_ns = std::max(last_ns, scan.stamp_ns);
    pipe.addScan(s, scan);
    measureScan(s, scan);
    const double f = source->progress();
    if (f >= 0) progress.update(static_cast<int64_t>(f * 1000));
  }
  pipe.flush();
  if (smoother) {
    smoother->flush();
    r.smoother_max_held = static_cast<int64_t>(smoother->maxHeld());
    r.smoother_dropped_hidden = smoother->droppedHidden();
  }
  progress.finish();
  if (csv) csv->close();
  if (poses_csv) poses_csv->close();
  for (std::size_t i = 0; i < moving.size(); ++i)
    if (!moving[i].empty()) r.moving_sensors.push_back(moving[i]);
  if (poser) {
    r.platform_posed_scans = poser->placed();
    r.platform_no_pose_scans = poser->noPose();
  }

  r.updates = pipe.updates();
  r.unique_tracks = pipe.tracker().stats().confirmed_ever;
  r.static_support_lost = pipe.tracker().stats().static_support_lost;
  r.duration_s = any ? nsToSeconds(last_ns - first_ns) : 0.0;
  r.first_stamp_s = nsToSeconds(first_ns);
  for (std::size_t i = 0; i < site.sensors.size(); ++i) {
    const auto& c = pipe.counters()[i];
    r.sensors.push_back({site.sensors[i].name, fed_topic[i], c.scans, c.detections, c.dropped});
    r.sensors.back().reference = pipe.referencePath(static_cast<int>(i));
    r.scans += c.scans;
    if (const BumpGuard* g = pipe.bumpGuard()) {
      SensorSummary& x = r.sensors.back();
      const auto& w = g->watch(static_cast<int>(i));
      x.bump_reference = g->referencePath(static_cast<int>(i));
      x.mismatch_mean = w.verdicts() > 0 ? w.sumMismatch() / static_cast<double>(w.verdicts()) : -1.0;
      x.mismatch_max = w.maxMismatch();
      x.bump_excluded = c.bump_excluded;
      x.bump_state = calibration::bumpStateName(w.state());
    }
  }
  if (const BumpGuard* g = pipe.bumpGuard()) r.bump_events = g->events();
  r.rows = static_cast<int64_t>(r.track_rows.size());
  staticStructureCheck(pipe, own_grid ? *own_grid : *pipe.evidence(), confirmed_rows, r);
  for (std::size_t s = 0; s < site.sensors.size(); ++s) {
    const auto* det = pipe.detector(static_cast<int>(s));
    const auto* bg = det ? det->background() : nullptr;
    if (!bg) continue;
    for (std::size_t b = 0; b < bg->beams(); ++b) {
      const float range = bg->nearestBackground(b);
      if (!std::isfinite(range)) continue;
      const double a = bg->angleMinRad() + static_cast<double>(b) * bg->angleIncrementRad();
      const geometry::Pose2 T = site.platform ? pipe.site().sensors[s].poseOrIdentity() : poses[s];
      r.background_points.push_back(T * Eigen::Vector2d(range * std::cos(a), range * std::sin(a)));
    }
  }
  std::string skips = source->skips().summary();
  if (topic_skips.total() > 0) skips += "; " + topic_skips.summary();
  if (pipe.skips().total() > 0) skips += "; " + pipe.skips().summary();
  r.skips = skips;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!o.tracks_png.empty())
    renderTracksPng(o.tracks_png, r.track_rows, site, r.background_points,
                    std::to_string(r.unique_tracks) + " tracks, " + std::to_string(r.scans) + " scans");
  if (!o.summary_json.empty()) {
    std::ofstream js(o.summary_json);
    if (!js) throw InputError(o.summary_json + ": cannot create the summary JSON");
    js << summaryJson(r, o, popt);
    if (!js) throw InputError(o.summary_json + ": write failed");
  }
  if (!o.quiet)
    std::cerr << "laflector-tracker: " << r.scans << " scans, " << r.updates << " updates, " << r.unique_tracks
              << " tracks (max " << r.max_concurrent << " at once), " << r.wall_s << " s\n";
  return r;
}

std::string summaryJson(const OfflineResult& r, const OfflineOptions& o, const PipelineOptions& p) {
  std::ostringstream s;
  s.precision(10);
  s << "{\n"
    << "  \"unique_tracks\": " << r.unique_tracks << ",\n"
    << "  \"max_concurrent\": " << r.max_concurrent << ",\n"
    << "  \"scans\": " << r.scans << ",\n"
    << "  \"wall_s\": " << r.wall_s << ",\n"
    << "  \"updates\": " << r.updates << ",\n"
    << "  \"rows\": " << r.rows << ",\n"
    << "  \"occluded_rows\": " << r.occluded_rows << ",\n"
    << "  \"smoothed\": " << (o.smooth ? "true" : "false") << ",\n"
    << "  \"smoothing_lag_s\": " << p.tracker.smoothing.lag_s << ",\n"
    << "  \"smoother_max_held\": " << r.smoother_max_held << ",\n"
    << "  \"smoother_dropped_hidden\": " << r.smoother_dropped_hidden << ",\n"
    << "  \"duration_s\": " << r.duration_s << ",\n"
    << "  \"scans_per_s\": " << (r.wall_s > 0 ? r.scans / r.wall_s : 0.0) << ",\n"
    << "  \"max_on_static_s\": " << r.max_on_static_s << ",\n"
    << "  \"max_on_static_track\": " << r.max_on_static_track << ",\n"
    << "  \"max_on_static_from_s\": " << r.max_on_static_from_s << ",\n"
    << "  \"max_on_static_at_m\": [" << r.max_on_static_at_m.x() << ", " << r.max_on_static_at_m.y() << "],\n"
    << "  \"max_on_background_s\": " << r.max_on_background_s << ",\n"
    << "  \"evidence_static_cells\": " << r.evidence_static_cells << ",\n"
    << "  \"static_support_lost\": " << r.static_support_lost << ",\n"
    << "  \"input\": \"" << jsonEscape(o.input) << "\",\n"
    << "  \"site\": \"" << jsonEscape(o.site_path) << "\",\n"
    << "  \"model\": \"" << tracking::motionModelName(p.tracker.motion.model) << "\",\n"
    << "  \"reorder_window_s\": " << p.reorder_window_s << ",\n"
    << "  \"warmup_s\": " << (std::isfinite(o.warmup_s) ? std::to_string(o.warmup_s) : std::string("\"all\"")) << ",\n"
    << "  \"options\": \"" << jsonEscape(o.options_path.empty() ? "built-in defaults" : o.options_path) << "\",\n"
    << "  \"reference\": \"" << jsonEscape(r.reference) << "\",\n"
    << "  \"skips\": \"" << jsonEscape(r.skips) << "\",\n";
  if (!r.moving_sensors.empty()) {
    s << "  \"moving_sensors\": [";
    for (std::size_t i = 0; i < r.moving_sensors.size(); ++i)
      s << (i ? ", " : "") << "\"" << jsonEscape(r.moving_sensors[i]) << "\"";
    s << "],\n";
  }
  if (!r.platform_source.empty()) {
    s << "  \"platform\": {\"pose_source\": \"" << jsonEscape(r.platform_source)
      << "\", \"posed_scans\": " << r.platform_posed_scans << ", \"no_pose_scans\": " << r.platform_no_pose_scans
      << ", \"notes\": [";
    for (std::size_t i = 0; i < r.platform_notes.size(); ++i)
      s << (i ? ", " : "") << "\"" << jsonEscape(r.platform_notes[i]) << "\"";
    s << "]},\n";
  }
  s << "  \"sensors\": [";
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& x = r.sensors[i];
    s << (i ? ",\n" : "\n") << "    {\"name\": \"" << jsonEscape(x.name) << "\", \"topic\": \"" << jsonEscape(x.topic)
      << "\", \"scans\": " << x.scans << ", \"detections\": " << x.detections << ", \"dropped\": " << x.dropped
      << ", \"reference\": \"" << jsonEscape(x.reference) << "\", \"bump_reference\": \"" << jsonEscape(x.bump_reference) << "\", \"background_mismatch_mean\": "
      << x.mismatch_mean << ", \"background_mismatch_max\": " << x.mismatch_max
      << ", \"bump_excluded_scans\": " << x.bump_excluded << ", \"bump_state\": \""
      << (x.bump_state.empty() ? "off" : x.bump_state) << "\"}";
  }
  s << "\n  ],\n  \"bump_threshold\": " << p.bump.check.threshold << ",\n  \"bump_events\": [";
  for (std::size_t i = 0; i < r.bump_events.size(); ++i) {
    const auto& e = r.bump_events[i];
    char t[32];
    std::snprintf(t, sizeof t, "%.6f", nsToSeconds(e.stamp_ns));
    s << (i ? ",\n" : "\n") << "    {\"t\": " << t << ", \"sensor\": \"" << jsonEscape(e.sensor_name)
      << "\", \"event\": \"" << calibration::bumpEventName(e.kind) << "\", \"mismatch\": " << e.mismatch;
    if (e.kind == calibration::BumpEvent::Kind::kRecalibrated ||
        e.kind == calibration::BumpEvent::Kind::kRecalibrationFailed) {
      s << ", \"new_pose\": {\"x\": " << e.new_pose.x << ", \"y\": " << e.new_pose.y
        << ", \"yaw_deg\": " << geometry::radToDeg(e.new_pose.yaw) << "}, \"residual_rms_m\": " << e.residual_rms_m;
    }
    s << ", \"message\": \"" << jsonEscape(e.message) << "\"}";
  }
  s << (r.bump_events.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return s.str();
}

}  // namespace laflector::tracker_app
