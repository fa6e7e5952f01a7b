#pragma once
/// @file What laflector-tracker writes: the tracks CSV, tracks_t messages
/// (LCM log or live TRACKS), and a picture of the tracks over the site.

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "geometry/pose2.h"
#include "site/site.h"
#include "tracking/tracker.h"

namespace laflector::tracker_app {

/// Columns: t,track_id,x,y,vx,vy,state,sigma_x_m,sigma_y_m,age_s,since_seen_s,sensors
/// (t in seconds on the scans' stamp clock, site frame [m, m/s]; sensors that
/// saw the track in the last second, '|'-separated). One row per confirmed
/// and per occluded track (state `occluded`: hidden, at its predicted
/// position) per update, coasting tracks too when include_coasting; the same
/// tracks laflector-eval scores by default.
class TracksCsvWriter {
 public:
  /// Throws InputError naming the path when it cannot be created.
  /// Rows reach the stream in chunks of `buffer_bytes` (0: at every write(), as live mode wants).
  explicit TracksCsvWriter(const std::string& path, bool include_coasting = false, std::size_t buffer_bytes = 64 * 1024);
  ~TracksCsvWriter();  ///< writes what is still buffered (close() reports errors)
  TracksCsvWriter(const TracksCsvWriter&) = delete;
  TracksCsvWriter& operator=(const TracksCsvWriter&) = delete;
  void write(int64_t stamp_ns, const std::vector<tracking::TrackView>& tracks, const site::Site& site);
  int64_t rows() const { return rows_; }
  void close();

 private:
  /// The sensors column of a mask (cached: a few masks recur).
  const std::string& sensorsOf(uint64_t mask, const site::Site& site);
  std::string path_;
  std::ofstream out_;
  bool include_coasting_;
  int64_t rows_ = 0;
  std::unordered_map<uint64_t, std::string> sensor_lists_;
  /// Rows formatted, not yet handed to the stream (one stream write per
  /// ~64 KB instead of three per row).
  std::string pending_;
  std::size_t buffer_bytes_;
};

/// One row of a tracks CSV as read back.
struct TrackRow {
  double t = 0;
  int64_t id = 0;
  double x = 0, y = 0, vx = 0, vy = 0;
};
/// Reads the first six columns of a tracks CSV (header required); throws InputError.
std::vector<TrackRow> readTracksCsv(const std::string& path);

/// Encoded laflector_lcm::tracks_t of one update (all fields filled).
std::vector<uint8_t> encodeTracks(int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks,
                                  const site::Site& site);

/// Writes TRACKS events into an LCM log file (event time = update stamp).
class TracksLogWriter {
 public:
  explicit TracksLogWriter(const std::string& path);
  ~TracksLogWriter();
  void write(int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks,
             const site::Site& site);
  int64_t events() const { return events_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int64_t events_ = 0;
};

struct RenderOptions {
  double pixels_per_m = 60.0;
  double margin_m = 1.0;
  int max_size_px = 1600;
  /// A site on a moving platform: its path in the site frame (drawn as a dark
  /// line, the platform at its end), and its sensors drawn at the last pose
  /// times their mount instead of at their mount.
  std::vector<Eigen::Vector2d> platform_path;
  std::optional<geometry::Pose2> platform_last;
};

/// PNG of the track paths (one colour per id, start dot, end arrow) over
/// the sensors (triangles) and optional static points (e.g. each sensor's
/// learnt background, site frame). Throws InputError when it cannot write.
void renderTracksPng(const std::string& path, const std::vector<TrackRow>& rows, const site::Site& site,
                     const std::vector<Eigen::Vector2d>& static_points, const std::string& title,
                     RenderOptions options = {});

/// Calls its argument for every row, in time order (it may be called twice).
using TrackRowVisitor = std::function<void(const std::function<void(const TrackRow&)>&)>;
/// The same picture from rows read twice (bounds, then paths) and never held:
/// memory per track, not per row (laflector-tracker's rows stream to disk).
void renderTracksPng(const std::string& path, const TrackRowVisitor& rows, const site::Site& site,
                     const std::vector<Eigen::Vector2d>& static_points, const std::string& title,
                     RenderOptions options = {});

}  // namespace laflector::tracker_app
