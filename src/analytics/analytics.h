#pragma once
/// @file The figures people run LaFlector for: how many are in the room over
/// time, how many distinct visitors, where they linger (dwell per zone), how
/// many cross each counting line each way, where they spend time (heatmap),
/// and who comes close to whom for how long (proximity events). Computed from
/// a TrackSet (tracker output or ground truth) and the site's zones and lines.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "analytics/tracks.h"
#include "geometry/polygon.h"
#include "site/site.h"

namespace laflector::analytics {

struct AnalyticsOptions {
  /// Tracks shorter than this are ignored everywhere (ghosts, fragments) [s].
  double min_track_duration_s = 1.0;
  /// Tracks with fewer samples are ignored everywhere.
  int min_track_samples = 3;
  /// Two samples of one track further apart than this mean the person was
  /// not seen in between: not present, not in a zone [s].
  double max_gap_s = 2.0;
  /// Step of the people-in-the-room series (occupancy chart, CSV) [s].
  double occupancy_step_s = 1.0;
  /// Leaving a zone for less than this does not end the visit [s]
  /// (a person standing on the boundary is one visit, not many).
  double zone_exit_grace_s = 1.0;
  /// Visits shorter than this are not counted as entries [s].
  double zone_min_visit_s = 0.0;
  /// A track changes side of a counting line only once it is this far from
  /// the line, so jitter on the line is not a crossing each time [m].
  double line_hysteresis_m = 0.05;
  /// Heatmap cell size [m].
  double heatmap_cell_m = 0.25;
  /// Margin around the site and tracks for the heatmap bounds [m].
  double heatmap_margin_m = 0.5;
  /// Two people closer than this are "in proximity" [m].
  double proximity_distance_m = 1.5;
  /// Proximity shorter than this is not an event [s].
  double proximity_min_duration_s = 5.0;
  /// Time step at which pairs are compared [s].
  double proximity_step_s = 0.2;
  /// Apart for less than this does not split one proximity event into two [s].
  double proximity_merge_gap_s = 1.0;
};

/// Loads options from YAML (every key above, same names); unknown keys are a
/// ConfigError naming the key and file. Absent keys keep their defaults.
AnalyticsOptions loadAnalyticsOptions(const std::string& path);

/// Presence of one track: the spans of time it was seen (split at gaps).
struct Span {
  double begin_s = 0.0, end_s = 0.0;
};

struct OccupancySample {
  double t_s = 0.0;
  int people = 0;             ///< tracks present at t_s
  std::vector<int> per_zone;  ///< people inside each site zone at t_s (site order)
};

struct ZoneVisit {
  int64_t track_id = 0;
  double enter_s = 0.0, exit_s = 0.0;
  double duration() const { return exit_s - enter_s; }
};

struct ZoneStats {
  std::string name;
  std::vector<ZoneVisit> visits;  ///< by enter time
  int entries = 0;                ///< = visits.size()
  int unique_visitors = 0;        ///< distinct tracks with a visit
  int max_concurrent = 0;         ///< most people inside at once
  double dwell_mean_s = 0.0;      ///< mean visit duration (0 without visits)
  double dwell_median_s = 0.0;
  double dwell_max_s = 0.0;
  double dwell_total_s = 0.0;     ///< person-seconds inside
};

struct LineCrossing {
  double t_s = 0.0;
  int64_t track_id = 0;
  bool entry = true;  ///< right-to-left looking from a to b
  Eigen::Vector2d where_m{0, 0};
};

struct LineStats {
  std::string name;
  int entries = 0, exits = 0;
  std::vector<LineCrossing> crossings;  ///< by time
};

/// Person-seconds per cell; cell (r, c) covers x in [x0 + c*cell, ..+cell),
/// y in [y0 + r*cell, ..+cell) (row 0 at the lowest y).
struct Heatmap {
  double x0_m = 0.0, y0_m = 0.0, cell_m = 0.25;
  int rows = 0, cols = 0;
  std::vector<double> seconds;  ///< rows*cols, row-major
  double at(int r, int c) const { return seconds[static_cast<std::size_t>(r * cols + c)]; }
  double maxValue() const;
};

struct ProximityEvent {
  int64_t id_a = 0, id_b = 0;  ///< id_a < id_b
  double start_s = 0.0, end_s = 0.0;
  double min_distance_m = 0.0;
  double duration() const { return end_s - start_s; }
};

struct AnalyticsResult {
  double t_begin_s = 0.0, t_end_s = 0.0;  ///< first and last sample of kept tracks
  int unique_visitors = 0;                 ///< kept tracks (distinct identities)
  int tracks_ignored = 0;                  ///< shorter than the options allow
  int max_concurrent = 0;                  ///< most people present at once
  double max_concurrent_t_s = 0.0;         ///< when that was first reached
  double visit_mean_s = 0.0;               ///< mean time a kept track was present
  std::vector<int64_t> visitor_ids;        ///< ids of kept tracks
  std::vector<std::vector<Span>> presence; ///< per kept track (visitor_ids order)
  std::vector<OccupancySample> occupancy;  ///< every occupancy_step_s over [t_begin, t_end]
  std::vector<ZoneStats> zones;            ///< site order
  std::vector<LineStats> lines;            ///< site order
  Heatmap heatmap;
  std::vector<ProximityEvent> proximity;   ///< by start time
};

/// Computes every figure. Tracks are taken as they are (tracker or ground
/// truth); only the filtering of AnalyticsOptions is applied.
AnalyticsResult analyze(const site::Site& site, const TrackSet& tracks, const AnalyticsOptions& options = {});

/// Point in polygon (even-odd rule): geometry::insidePolygon, also under its
/// analytics name for the zone code and its callers.
using geometry::insidePolygon;

/// Counts crossings of one counting line by many tracks, one position at a
/// time (offline over samples, live over TRACKS messages), with hysteresis.
class LineCounter {
 public:
  LineCounter(site::CountingLine line, double hysteresis_m);
  /// Feeds one position of one track; returns a crossing when this position
  /// completes one (the time is interpolated where the path meets the line).
  bool update(int64_t track_id, double t_s, const Eigen::Vector2d& p, LineCrossing* crossing = nullptr);
  /// Forgets a track (deleted); its side is no longer remembered.
  void forget(int64_t track_id);
  int entries() const { return entries_; }
  int exits() const { return exits_; }
  const site::CountingLine& line() const { return line_; }

 private:
  struct State {
    int side = 0;  ///< -1 right, +1 left, 0 unknown yet
    double t_s = 0.0;
    Eigen::Vector2d p{0, 0};  ///< last position clearly on `side`
  };
  site::CountingLine line_;
  double hysteresis_m_;
  std::unordered_map<int64_t, State> states_;
  int entries_ = 0, exits_ = 0;
};

}  // namespace laflector::analytics
