#include "view/view_cli.h"

namespace laflector::view {

void addViewFlags(CLI::App& app, RenderJob& j) {
  app.add_option("--site", j.site_path, "site file")->required();
  app.add_option("--input", j.input, "recording (ROS 1/2 bag, rawlog, LCM log)");
  app.add_option("--topic", j.view.topics, "read only these scan topics (a one-sensor site takes the one given)");
  app.add_flag("--live", j.live, "live: SCAN_/DETECTIONS_/STATUS_<sensor>, TRACKS, ZONE_COUNTS from LCM");
  app.add_option("--lcm-url", j.lcm_url, "live: LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--live-tracker", j.live_tracker,
                 "live: track the scans in the viewer: auto (when no TRACKS arrive), always, never");
  app.add_option("--live-warmup", j.live_warmup_s,
                 "live: the viewer's tracker learns the site from each sensor's first S seconds of scans before "
                 "tracking them [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bounds", j.bounds_m, "fixed view XMIN YMIN XMAX YMAX [m] (default: from the site and scans)")
      ->expected(4);
  app.add_option("--stale-after", j.stale_after_s, "live: a sensor silent this long is STALE [s]");
  app.add_option("--tracks", j.tracks_csv, "tracks CSV (default: run the tracker on the recording)");
  app.add_option("--render", j.video_out, "video file (.mp4 or .avi)");
  app.add_option("--snapshot", j.snapshot, "PNG of the last frame");
  app.add_option("--snapshots", j.snapshots_dir, "folder for PNG snapshots");
  app.add_option("--snapshot-every", j.snapshot_every_s, "seconds of recording between snapshots");
  app.add_option("--save-tracks", j.save_tracks, "write the tracks drawn as CSV (t,track_id,x,y,vx,vy)");
  app.add_flag("--check-people", j.check_people,
               "check that every person drawn has a return within 0.35 m or something in front of them (if hidden)");
  app.add_flag("--window", j.window, "interactive window (space, arrows, ,/., Home/End, +/-, t, w, p, q)");
  app.add_option("--screenshot", j.screenshot, "window: also save the first frame shown");
  app.add_option("--exit-after-frames", j.exit_after_frames, "close after N frames");
  app.add_option("--start", j.start_s, "skip the first S seconds");
  app.add_option("--duration", j.duration_s, "render S seconds (0 = all; live: wall-clock seconds, 0 = until q/Ctrl-C)");
  app.add_option("--fps", j.view.fps, "frames per second");
  app.add_option("--speed", j.view.speed, "recording seconds per video second");
  app.add_option("--width", j.view.width_px, "frame width [px]");
  app.add_option("--height", j.view.height_px, "frame height [px]");
  app.add_flag("--waypoints,!--no-waypoints", j.view.waypoints, "draw trail way-points");
  app.add_flag("!--no-trails", j.view.trails, "do not draw trails");
}

}  // namespace laflector::view
