#include "tracker_app/tracker_cli.h"

#include <csignal>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "tracker_app/offline_batch.h"

namespace laflector::tracker_app {

namespace {
std::atomic<bool> g_stop{false};
// A folder that is not itself a recording (a ROS 2 bag) and holds one.
bool isFolderOfRecordings(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec) || sensors::detectFormat(path) != sensors::RecordingFormat::kUnknown)
    return false;
  for (const auto& e : std::filesystem::directory_iterator(path, ec))
    if (sensors::detectFormat(e.path().string()) != sensors::RecordingFormat::kUnknown) return true;
  return false;
}
extern "C" void onStopSignal(int) { g_stop.store(true); }
}  // namespace

void addTrackerFlags(CLI::App& app, TrackerAppArgs& a) {
  OfflineOptions& o = a.offline;
  o.threads = 0;  // the app's default: every core
  o.keep_track_rows = false;  // the rows are in the files: memory independent of the recording's length
  app.add_option("--site", o.site_path, "site file (sensors, poses)")->required();
  app.add_option("--input", a.inputs,
                 "recording: ROS 1 bag, ROS 2 bag folder, MRPT rawlog or LCM log; several (or a folder of them): "
                 "one output of each kind per recording, OUT_<name>.ext, tracked in parallel");
  app.add_option("--threads", o.threads,
                 "offline: threads (default: the machine's cores; 1 = one thread); the same output for any count")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--topic", o.topics, "read only these scan topics (a one-sensor site takes the one given)");
  app.add_option("--tracks-csv", o.tracks_csv, "output CSV t,track_id,x,y,vx,vy,...");
  app.add_option("--summary-json", o.summary_json, "output summary JSON");
  app.add_option("--tracks-lcmlog", o.tracks_lcmlog, "output LCM log of TRACKS (tracks_t)");
  app.add_option("--tracks-png", o.tracks_png, "output PNG of the tracks over the learnt background (a platform site: over its map, with the platform's path)");
  app.add_option("--platform-poses-csv", o.platform_poses_csv,
                 "output CSV t,x,y,yaw_rad: the platform's site pose at every scan used (site with platform:)");
  app.add_option("--options", o.options_path, "tracker options YAML (e.g. maps/tracker_default.yaml)");
  app.add_option("--detector-options", o.detector_options_path, "detector options YAML");
  app.add_option("--background", o.background_dir, "folder of learnt backgrounds <sensor>.yaml");
  app.add_option("--reference", o.reference_dir,
                 "folder of the empty-site reference background_<sensor>.yaml (default: the site's reference:)");
  app.add_flag("--no-reference", [&o](int64_t) { o.use_reference = false; },
               "ignore the empty-site reference (standing people from shape only)");
  app.add_option("--bump-options", o.bump_options_path, "bumped-sensor check options YAML (maps/bump_default.yaml)");
  app.add_option("--bump-reference", o.bump_reference_dir, "folder of reference backgrounds (default: the site map's)");
  app.add_flag("--auto-recalibrate", o.auto_recalibrate, "recalibrate a bumped sensor in place from its next scans");
  app.add_option("--recalibrated-out", o.recalibrated_out, "after a recalibration in place, write the site there");
  app.add_flag("--no-bump-check", [&o](int64_t) { o.bump_check = false; }, "do not check sensors for bumps");
  app.add_option("--model", o.model, "motion model: kalman (default) or particle");
  app.add_option("--reorder-window", o.reorder_window_s, "reorder window [s] (offline 0.5, live 0.1)")
      ->each([&a](const std::string&) { a.reorder_window_given = true; });
  app.add_option("--warmup", o.warmup_s, "offline: learn backgrounds from this much of the start first [s] (default: all; 0 = off)");
  app.add_flag("--csv-coasting", o.include_coasting, "CSV: coasting tracks too");
  app.add_flag("--no-smooth", [&o](int64_t) { o.smooth = false; },
               "offline: write the online estimate, not the fixed-lag smoothed tracks");
  app.add_flag("--live", a.run_live, "live: subscribe SCAN_/DETECTIONS_ of the site's sensors, publish TRACKS");
  app.add_option("--lcm-url", a.live.lcm_url, "live: LCM URL");
  app.add_option("--duration", a.live.duration_s, "live: stop after S seconds (0 = until killed)");
  app.add_flag("--quiet", o.quiet, "no log lines, no progress bar");
}

void runTrackerApp(TrackerAppArgs a) {
  OfflineOptions& o = a.offline;
  if (!a.run_live) {
    // One --input that is a recording (or nothing, or a folder with no
    // recording in it: the errors as always): the job as always. Several,
    // or a folder of recordings: one output each.
    const bool batch = a.inputs.size() > 1 || (a.inputs.size() == 1 && isFolderOfRecordings(a.inputs[0]));
    if (!batch) {
      o.input = a.inputs.empty() ? std::string() : a.inputs.front();
      runOfflineFile(o);
      return;
    }
    const std::vector<std::string> recordings = expandInputs(a.inputs);
    if (o.site_path.empty()) throw ConfigError("--site is required");
    if (o.tracks_csv.empty()) throw ConfigError("--tracks-csv is required");
    int failed = 0;
    for (const BatchRow& r : runOfflineBatch(o, recordings, std::cout)) failed += r.ok ? 0 : 1;
    if (failed > 0)
      throw InputError(std::to_string(failed) + " of " + std::to_string(recordings.size()) + " recordings failed");
    return;
  }
  LiveOptions& l = a.live;
  l.site_path = o.site_path, l.options_path = o.options_path, l.detector_options_path = o.detector_options_path;
  l.background_dir = o.background_dir, l.reference_dir = o.reference_dir, l.use_reference = o.use_reference;
  l.model = o.model, l.tracks_csv = o.tracks_csv, l.quiet = o.quiet;
  l.bump_options_path = o.bump_options_path, l.bump_reference_dir = o.bump_reference_dir;
  l.auto_recalibrate = o.auto_recalibrate, l.bump_check = o.bump_check, l.recalibrated_out = o.recalibrated_out;
  if (a.reorder_window_given) l.reorder_window_s = o.reorder_window_s;
  g_stop.store(false);
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  runLive(l, &g_stop);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace laflector::tracker_app
