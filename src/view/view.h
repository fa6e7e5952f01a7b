#pragma once
/// @file laflector-view: what the sensors see and what the tracker makes of
/// it, drawn over the site: the site outline, the sensors and their fields
/// of view, raw points coloured per sensor, moving points (the detection
/// front end's foreground), tracks with id, velocity arrow, trail and
/// way-points, and live counts per zone and counting line.
///
/// Log mode: a recording is first read into memory and tracked (unless a
/// tracks CSV is given), so frames can be drawn at any time: headless to
/// MP4/AVI and PNG snapshots, or in a window with pause, seek and speed.
/// Live mode (live_view.cpp): the same drawing from LCM traffic as it comes.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analytics/live_counter.h"
#include "analytics/tracks.h"
#include "plot/plot.h"
#include "sensors/scan.h"
#include "site/site.h"

namespace laflector::view {

struct ViewOptions {
  int width_px = 1280;          ///< frame size (even, for video codecs)
  int height_px = 720;
  double fps = 10.0;            ///< video frames per second
  double speed = 1.0;           ///< recording seconds per video second
  double trail_s = 5.0;         ///< trail length [s]
  bool trails = true;           ///< draw trails
  bool waypoints = false;       ///< draw the samples of each trail as dots
  bool raw_points = true;       ///< draw every return
  bool moving_points = true;    ///< draw the moving (foreground) points
  bool fov = true;              ///< draw each sensor's field of view
  double view_range_m = 8.0;    ///< returns further than this do not widen the view [m]
  double max_gap_s = 2.0;       ///< tracks CSV: interpolate across gaps up to this [s]
  double hold_s = 0.3;          ///< a track is drawn this long after its last sample [s]
  bool progress = true;         ///< progress bar on stderr
  std::vector<std::string> topics;  ///< --topic: read only these scan topics (empty = all)
};

/// The recording in memory, with what was derived from it.
struct Recording {
  std::vector<sensors::Scan> scans;  ///< in time order
  std::vector<int> sensor;           ///< site sensor index per scan (-1: not in the site)
  /// Moving points per scan, site frame (empty when detection is off).
  std::vector<std::vector<Eigen::Vector2d>> moving;
  analytics::TrackSet tracks;        ///< given (CSV) or computed by the tracker
  bool tracks_computed = false;      ///< true when the tracker made them
  double t_begin_s = 0.0, t_end_s = 0.0;
};

/// Reads a recording (sensors::openRecording) and runs the detection front
/// end and, when `tracks` is null, the tracker over it.
Recording loadRecording(const site::Site& site, const std::string& path, const analytics::TrackSet* tracks,
                        const ViewOptions& options = {});

/// A track as drawn at one instant.
struct TrackAt {
  int64_t id = 0;
  Eigen::Vector2d p{0, 0}, v{0, 0};
  bool occluded = false;               ///< hidden (tracker state occluded): drawn as a ring
  std::vector<Eigen::Vector2d> trail;  ///< oldest first, ends at p
};
/// Bounds a view of these scans needs: the site (zones, lines, sensors) and
/// every return within options.view_range_m of its sensor, padded 0.5 m.
/// `poses[k]` is the site pose of `scans[k]`'s sensor.
plot::Bounds viewBounds(const site::Site& site, const std::vector<const sensors::Scan*>& scans,
                        const std::vector<geometry::Pose2>& poses, const std::vector<Eigen::Vector2d>& points,
                        const ViewOptions& options);

/// Drawing options for `rec`'s tracks: for tracks the viewer computed (one
/// sample per tracker update) samples are joined across at most
/// kComputedMaxGapS and a track is drawn kComputedHoldS past its last one;
/// a tracks CSV keeps o.max_gap_s / o.hold_s.
constexpr double kComputedMaxGapS = 0.35;
constexpr double kComputedHoldS = 0.15;
ViewOptions drawingOptions(const Recording& rec, const ViewOptions& o);

/// Tracks present at t_s (interpolated), with their trails.
std::vector<TrackAt> tracksAt(const analytics::TrackSet& tracks, double t_s, const ViewOptions& o);

/// Everything one frame shows; log mode builds it from a Recording, live
/// mode from the newest LCM messages. Pointers must outlive draw().
struct Frame {
  struct SensorScan {
    int sensor = 0;                       ///< site sensor index
    const sensors::Scan* scan = nullptr;  ///< its newest scan
    bool grey = false;                    ///< drawn grey (the sensor is STALE/ERROR/ENDED)
  };
  std::vector<SensorScan> scans;
  std::vector<Eigen::Vector2d> moving;    ///< moving points / detections, site frame
  std::vector<TrackAt> tracks;
  analytics::LiveCounts counts;           ///< shown in the panel (sized like the site's zones/lines)
  /// Per site sensor: "" when it is fine, else a short state ("no scan", "STALE", ...).
  std::vector<std::string> sensor_state;
  std::string time_text;                  ///< e.g. "t = 3.0 s / 25.5 s" or "live 12.3 s"
  double progress = -1.0;                 ///< time bar fraction in [0, 1]; < 0: no bar
  std::string tracks_source;              ///< legend line, e.g. "tracks: from CSV"
  std::vector<std::string> status_lines;  ///< extra panel lines (live: message counts)
  /// A site on a moving platform (live: PLATFORM_POSE): where it is now
  /// (drawn as a triangle along its heading; the sensors' points are placed
  /// at it * their mounts) and where it went (oldest first, drawn as a line).
  std::optional<geometry::Pose2> platform;
  std::vector<Eigen::Vector2d> platform_path;
};

/// Draws frames of one recording, or of live data.
class Renderer {
 public:
  Renderer(const site::Site& site, const Recording& rec, const ViewOptions& options);
  /// Live: a fixed view of `bounds` (no recording); fields of view come
  /// with setSensorView().
  Renderer(const site::Site& site, const plot::Bounds& bounds, const ViewOptions& options);
  ~Renderer();
  /// The frame at recording time t_s (seconds on the scans' clock).
  cv::Mat render(double t_s);
  /// Draws a frame built by the caller (live mode).
  cv::Mat draw(const Frame& frame);
  /// Field of view [rad] and drawn range [m] of site sensor i (redraws the background).
  void setSensorView(int sensor, double fov_rad, double range_m);
  /// Several at once: the background is redrawn once.
  struct SensorView {
    int sensor = 0;
    double fov_rad = 0, range_m = 0;
  };
  void setSensorViews(const std::vector<SensorView>& views);
  bool hasSensorView(int sensor) const;
  /// Where a site point lands in the frames.
  cv::Point toPixel(const Eigen::Vector2d& p) const;
  const plot::MapView& mapView() const;
  ViewOptions& options();
  /// Sensor colour (site sensor index i).
  static cv::Scalar sensorColor(int i);
  /// Colour of the points of a sensor that is not delivering (STALE, ERROR, ENDED).
  static cv::Scalar staleColor();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RenderJob {
  std::string site_path;
  std::string input;           ///< recording
  std::string tracks_csv;      ///< optional: tracks instead of the tracker
  std::string video_out;       ///< .mp4 (mp4v) or .avi (MJPG); optional
  std::string snapshots_dir;   ///< optional: PNG every snapshot_every_s
  double snapshot_every_s = 0.0;
  double start_s = 0.0;        ///< skip this much of the recording
  double duration_s = 0.0;     ///< 0 = to the end
  bool window = false;         ///< interactive window (highgui)
  std::string save_tracks;     ///< optional: write the tracks drawn (CSV t,track_id,x,y,vx,vy)
  std::string screenshot;      ///< window mode: save the first shown frame here too
  int exit_after_frames = 0;   ///< window mode: close after this many frames (tests)
  std::string snapshot;        ///< optional: the last frame as PNG
  ViewOptions view;
  // Live mode (instead of `input`).
  bool live = false;
  std::string lcm_url;         ///< empty: LCM_DEFAULT_URL, else LCM's default
  /// Local tracking of the live scans: "auto" (when no TRACKS arrived for
  /// tracks_timeout_s), "always" (ignore TRACKS), "never".
  std::string live_tracker = "auto";
  double tracks_timeout_s = 2.0;
  double stale_after_s = 1.0;  ///< a sensor silent this long is drawn STALE [s]
  double warmup_s = 2.0;       ///< wait this long for every sensor's first scan to fix the view [s]
  /// Live: the viewer's own tracker learns the site (backgrounds, evidence
  /// grid: TrackerPipeline::warmUp, what laflector-tracker's warm-up pass
  /// gives a recording) from the first live_warmup_s of each sensor's scans
  /// before it tracks them; the panel says so meanwhile [s] (0: none).
  double live_warmup_s = 2.0;
  std::vector<double> bounds_m;  ///< optional fixed view: xmin, ymin, xmax, ymax [m]
  /// --check-people: check every frame's people against the scans
  /// (view/people_check.h) and report it; alone, nothing else needs doing.
  bool check_people = false;
};

struct RenderResult {
  int64_t frames = 0;
  int64_t snapshots = 0;
  int64_t scans = 0;
  int64_t tracks = 0;
  bool tracks_computed = false;
  // Live mode.
  int64_t messages = 0;         ///< LCM messages handled (scans, TRACKS, ...)
  int64_t tracks_messages = 0;  ///< TRACKS messages
  int64_t local_updates = 0;    ///< updates of the viewer's own tracker
  int64_t warmup_frames = 0;    ///< frames that said the viewer's tracker is warming up (live_warmup_s)
  /// --check-people: people drawn, and of them without a return nearby or
  /// an occluder (view/people_check.h), the longest such stretch [s].
  int64_t people_drawn = 0;
  int64_t people_unexplained = 0;
  int64_t people_unexplained_occluded = 0;  ///< of them, drawn hidden
  double longest_unexplained_s = 0.0;
  int64_t longest_unexplained_track = -1;
  double longest_unexplained_from_s = 0.0;  ///< seconds from the recording's start
};

/// Live mode of runView (job.live): LCM in, frames out until duration_s
/// (wall clock), `q` in the window, or the end of a file:// provider.
RenderResult runLiveView(const RenderJob& job);

/// laflector-view's job. Throws ConfigError/InputError.
RenderResult runView(const RenderJob& job);

}  // namespace laflector::view
