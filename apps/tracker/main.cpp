// laflector-tracker: fused multi-sensor people tracking, offline on a recording or live on LCM.
#include <CLI/CLI.hpp>
#include <iostream>

#include "tracker_app/live.h"

int main(int argc, char** argv) {
  laflector::tracker_app::OfflineOptions o;
  laflector::tracker_app::LiveOptions l;
  bool live = false;
  CLI::App app{"Tracks people over every sensor of a site: offline (--input) or live (--live)"};
  app.add_option("--site", o.site_path, "site file (sensors, poses)")->required();
  app.add_option("--input", o.input, "recording: ROS 1 bag, ROS 2 bag folder, MRPT rawlog or LCM log");
  app.add_option("--tracks-csv", o.tracks_csv, "output CSV t,track_id,x,y,vx,vy,...");
  app.add_option("--summary-json", o.summary_json, "output summary JSON");
  app.add_option("--tracks-lcmlog", o.tracks_lcmlog, "output LCM log of TRACKS (tracks_t)");
  app.add_option("--tracks-png", o.tracks_png, "output PNG of the tracks over the learnt background");
  app.add_option("--options", o.options_path, "tracker options YAML (e.g. maps/tracker_default.yaml)");
  app.add_option("--detector-options", o.detector_options_path, "detector options YAML");
  app.add_option("--background", o.background_dir, "folder of learnt backgrounds <sensor>.yaml");
  app.add_option("--bump-options", o.bump_options_path, "bumped-sensor check options YAML (maps/bump_default.yaml)");
  app.add_option("--bump-reference", o.bump_reference_dir, "folder of reference backgrounds (default: the site map's)");
  app.add_flag("--auto-recalibrate", o.auto_recalibrate, "recalibrate a bumped sensor in place from its next scans");
  app.add_option("--recalibrated-out", o.recalibrated_out, "after a recalibration in place, write the site there");
  app.add_flag("--no-bump-check", [&](int64_t) { o.bump_check = false; }, "do not check sensors for bumps");
  app.add_option("--model", o.model, "motion model: kalman (default) or particle");
  app.add_option("--reorder-window", o.reorder_window_s, "reorder window [s] (offline 0.5, live 0.1)");
  app.add_option("--warmup", o.warmup_s, "offline: learn backgrounds from this much of the start first [s] (default: all; 0 = off)");
  app.add_flag("--csv-coasting", o.include_coasting, "CSV: coasting tracks too");
  app.add_flag("--live", live, "live: subscribe SCAN_/DETECTIONS_ of the site's sensors, publish TRACKS");
  app.add_option("--lcm-url", l.lcm_url, "live: LCM URL");
  app.add_option("--duration", l.duration_s, "live: stop after S seconds (0 = until killed)");
  app.add_flag("--quiet", o.quiet, "no log lines, no progress bar");
  CLI11_PARSE(app, argc, argv);
  try {
    if (live) {
      l.site_path = o.site_path, l.options_path = o.options_path, l.detector_options_path = o.detector_options_path;
      l.background_dir = o.background_dir, l.model = o.model, l.tracks_csv = o.tracks_csv, l.quiet = o.quiet;
      l.bump_options_path = o.bump_options_path, l.bump_reference_dir = o.bump_reference_dir;
      l.auto_recalibrate = o.auto_recalibrate, l.bump_check = o.bump_check, l.recalibrated_out = o.recalibrated_out;
      if (app.count("--reorder-window")) l.reorder_window_s = o.reorder_window_s;
      laflector::tracker_app::runLive(l);
    } else {
      laflector::tracker_app::runOfflineFile(o);
    }
  } catch (const std::exception& e) {
    std::cerr << "laflector-tracker: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
