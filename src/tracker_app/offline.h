#pragma once
/// @file laflector-tracker offline: a recording in, tracks CSV (+ summary
/// JSON, + TRACKS LCM log) out. Deterministic: same input, same bytes out
/// (except wall_s in the summary).

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "platform/pose_provider.h"
#include "sensors/odometry.h"
#include "sensors/scan_source.h"
#include "tracker_app/track_output.h"
#include "tracker_app/tracker_pipeline.h"

namespace laflector::tracker_app {

struct OfflineOptions {
  std::string site_path;          ///< --site
  std::string input;              ///< --input (ROS 1 bag, ROS 2 bag folder, rawlog, LCM log)
  std::vector<std::string> topics;  ///< --topic: read only these scan topics (empty = all)
  std::string tracks_csv;         ///< --tracks-csv (required)
  std::string summary_json;       ///< --summary-json (optional)
  std::string tracks_lcmlog;      ///< --tracks-lcmlog (optional)
  std::string tracks_png;         ///< --tracks-png: picture of the tracks over the learnt background (optional)
  /// --platform-poses-csv: `t,x,y,yaw_rad`, the platform's site pose at
  /// every scan used (a site with `platform:` only).
  std::string platform_poses_csv;
  std::string options_path;       ///< --options: tracker options YAML (default: built-in = maps/tracker_default.yaml)
  std::string detector_options_path;  ///< --detector-options
  std::string background_dir;     ///< --background
  std::string reference_dir;      ///< --reference: empty-site reference folder (default: the site's `reference:`)
  bool use_reference = true;      ///< false: --no-reference
  std::string bump_options_path;  ///< --bump-options: calibration::BumpWatchOptions YAML (maps/bump_default.yaml)
  std::string bump_reference_dir; ///< --bump-reference: folder of reference backgrounds (default: see PipelineOptions)
  bool auto_recalibrate = false;  ///< --auto-recalibrate: recalibrate a bumped sensor in place (overrides the YAML)
  bool bump_check = true;         ///< false: --no-bump-check
  /// --recalibrated-out DIR: after each in-place recalibration, the site as
  /// now tracked (tracker_app/recalibrated_site.h), for the next start.
  std::string recalibrated_out;
  std::string model;              ///< --model kalman|particle (overrides the options file)
  double reorder_window_s = 0.5;  ///< --reorder-window [s]
  /// --warmup: the backgrounds are first learnt from this much of the
  /// recording's start (default: all of it), then tracking starts from its
  /// beginning, so people present from the first scan are tracked at once:
  /// a person who stands still from the first scan and walks off later
  /// reveals the surface behind them, and that farther surface is the
  /// background the tracking pass starts from (0 = off) [s].
  double warmup_s = std::numeric_limits<double>::infinity();
  bool include_coasting = false;  ///< --csv-coasting: coasting tracks in the CSV too
  /// false: --no-smooth. The outputs hold the fixed-lag smoothed tracks
  /// (tracking/fixed_lag_smoother.h, lag: the options' smoothing.lag_s);
  /// --no-smooth writes the online estimate, as live publishes it.
  bool smooth = true;
  bool header_clock = true;       ///< false: --record-clock (bag record time)
  bool progress = true;
  bool quiet = false;
  /// Also keep every published row in OfflineResult::track_rows (tests and
  /// in-process callers that score them). The app (addTrackerFlags) and
  /// several recordings at once do not: their rows go to the files as they
  /// are produced and memory stays bounded.
  bool keep_track_rows = true;
  /// --threads: 1 = the whole run on the calling thread; >= 2 = the
  /// recording is decoded ahead on a thread of its own and the outputs
  /// (smoother, files, running counts) are written on another, each stage
  /// in order: the same bytes out for any count. 0 = the machine's cores.
  int threads = 1;
  /// Called with the fraction of the recording read (each pass), on the
  /// thread that runs the job (several recordings at once: one bar).
  std::function<void(double)> on_progress;
};

struct SensorSummary {
  std::string name;
  std::string topic;   ///< the recording topic it was fed from
  int64_t scans = 0;
  int64_t detections = 0;
  int64_t dropped = 0;
  std::string bump_reference;       ///< reference background file; empty: not watched
  std::string reference;            ///< empty-site reference file; empty: none
  double mismatch_mean = -1.0;      ///< mean windowed background mismatch (-1: no verdict)
  double mismatch_max = -1.0;
  int64_t bump_excluded = 0;        ///< scans left out of tracking (bumped / suspect)
  std::string bump_state;           ///< at the end: no_reference, ok, suspect, bumped
};

struct OfflineResult {
  int64_t unique_tracks = 0;   ///< ids that were ever confirmed
  int64_t max_concurrent = 0;  ///< most confirmed tracks at one update
  int64_t scans = 0;           ///< scans tracked (all sensors)
  int64_t updates = 0;
  int64_t rows = 0;
  int64_t occluded_rows = 0;   ///< of them, rows of occluded tracks (hidden, predicted position)
  int64_t smoother_max_held = 0;  ///< most updates the smoother held at once (0: --no-smooth)
  int64_t smoother_dropped_hidden = 0;  ///< occluded rows of tracks that ended unseen, left out
  int64_t smoother_hidden_online = 0;   ///< occluded rows whose smoothed place was seen through: online estimate kept
  int64_t smoother_dropped_tail = 0;    ///< rows after the last detection of tracks that ended unseen, left out
  int64_t smoother_filled_births = 0;   ///< rows added between a track's first detection and its confirmation
  /// The scans kept for the smoother's hidden-row check (ScanHistory): the
  /// most at once and the memory they kept alive then (not in the summary).
  int64_t history_max_scans = 0;
  int64_t history_max_bytes = 0;
  double wall_s = 0;
  double duration_s = 0;       ///< first to last scan stamp
  double first_stamp_s = 0;
  /// Longest time one confirmed track spent on static structure: cells the
  /// site's evidence grid holds as static by the end of the run
  /// (mapping/evidence_grid.h) [s].
  double max_on_static_s = 0;
  int64_t max_on_static_track = -1;      ///< its id (-1: none)
  double max_on_static_from_s = 0;       ///< when that stay started (stamp clock) [s]
  Eigen::Vector2d max_on_static_at_m{0, 0};  ///< where it ended (site frame) [m]
  /// The measure before the evidence grid: longest stay within 0.12 m of a
  /// learnt background surface along a sensor's beam [s].
  double max_on_background_s = 0;
  int64_t evidence_static_cells = 0;     ///< static cells of the evidence grid at the end
  int64_t static_support_lost = 0;       ///< tracks deleted for sitting on static structure
  std::vector<SensorSummary> sensors;
  /// A site with `platform:`: where its pose came from, scans placed on it
  /// and scans left out for want of a pose at their stamp.
  std::string platform_source;
  int64_t platform_posed_scans = 0;
  int64_t platform_no_pose_scans = 0;
  int64_t platform_poor_scans = 0;   ///< scans placed while the ego-motion was poor (PoseStatus::kPoor)
  int64_t platform_poor_spells = 0;  ///< times it turned poor
  double platform_poor_s = 0.0;      ///< time spent poor [s]
  int64_t platform_recalled = 0;     ///< identities taken back by a newly confirmed track (TrackerStats::recalled)
  std::vector<platform::QualitySecond> platform_quality;  ///< the provider's quality per second
  std::vector<std::string> platform_notes;  ///< mounts taken from the recording, ...
  /// A static site: "sensor X is moving: declare a platform ..." for each
  /// sensor found moving (its scans were left out).
  std::vector<std::string> moving_sensors;
  /// Where the empty-site reference came from, or "none".
  std::string reference = "none";
  std::vector<calibration::BumpEvent> bump_events;
  std::string skips;           ///< skip summary
  /// Confirmed and occluded tracks per update (what the CSV holds by
  /// default); empty unless OfflineOptions::keep_track_rows.
  std::vector<TrackRow> track_rows;
  std::vector<Eigen::Vector2d> background_points;  ///< learnt static points, site frame (for pictures)
};

/// Loads --options/--detector-options/--model into pipeline options.
PipelineOptions loadPipelineOptions(const OfflineOptions& o);

/// Opens the recording afresh (the warm-up pass reads its start twice).
using SourceFactory = std::function<std::unique_ptr<sensors::ScanSource>()>;

/// Runs the whole job on a source (tests, the simulator's in-memory
/// recordings). Writes the outputs named in `o` (tracks_csv may be empty).
/// A site with `platform:` takes its odometry and static transforms from
/// `odometry` (nullptr: none).
OfflineResult runOffline(const site::Site& site, const SourceFactory& open, const OfflineOptions& o,
                         const sensors::OdometryLog* odometry = nullptr);

/// laflector-tracker's offline job: loads the site, opens the recording
/// (sensors::openRecording), runs, writes. Throws ConfigError/InputError.
OfflineResult runOfflineFile(const OfflineOptions& o);

/// The summary JSON text.
std::string summaryJson(const OfflineResult& r, const OfflineOptions& o, const PipelineOptions& p);

}  // namespace laflector::tracker_app
