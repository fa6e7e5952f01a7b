#pragma once
/// @file Trajectories as analytics sees them: per identity, time-ordered
/// positions in the site frame. Tracker output (CSV `t,track_id,x,y,vx,vy`)
/// and ground truth (CSV `t,person_id,x,y`) load into the same model, so the
/// same code computes the figures of both and tests can compare them.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "common/skip_counter.h"

namespace laflector::analytics {

/// One position of one identity.
struct TrackSample {
  double t_s = 0.0;     ///< time [s] (recording clock, or seconds since epoch live)
  double x_m = 0.0;     ///< site frame [m]
  double y_m = 0.0;     ///< site frame [m]
  double vx_mps = 0.0;  ///< velocity, site frame [m/s] (0 when the input has none)
  double vy_mps = 0.0;  ///< [m/s]
  /// Hidden from the sensors (tracker state `occluded`): a predicted position.
  bool occluded = false;
  /// Drawn (held, or joined to the next sample) no later than this [s]: the
  /// tracker stopped publishing the track then (laflector-view's own
  /// tracks: coasting unseen in clear view). +inf: no such limit.
  double not_after_s = std::numeric_limits<double>::infinity();
};

struct Track {
  int64_t id = 0;
  std::vector<TrackSample> samples;  ///< strictly increasing t_s
  double firstTime() const { return samples.empty() ? 0.0 : samples.front().t_s; }
  double lastTime() const { return samples.empty() ? 0.0 : samples.back().t_s; }
  double duration() const { return lastTime() - firstTime(); }
};

struct TrackSet {
  std::vector<Track> tracks;         ///< sorted by id
  std::string id_column = "track_id";  ///< "track_id" (tracker) or "person_id" (ground truth)
  bool has_velocity = false;         ///< the input had vx, vy columns

  std::size_t sampleCount() const;
  double firstTime() const;  ///< earliest sample [s] (0 when empty)
  double lastTime() const;   ///< latest sample [s] (0 when empty)
};

/// Collects samples in any order (rows of a CSV, live frames) and builds a
/// TrackSet: samples sorted by time, a repeated (id, t) keeps the first one
/// and counts a skip "duplicate time".
class TrackSetBuilder {
 public:
  void add(int64_t id, const TrackSample& s);
  TrackSet build(SkipCounter* skips = nullptr);

 private:
  struct Row {
    int64_t id;
    std::size_t order;
    TrackSample s;
  };
  std::vector<Row> rows_;
};

/// Reads a trajectory CSV. The header row names the columns: `t`, `x`, `y`,
/// an identity column (`track_id`, `person_id` or `id`) and optionally `vx`,
/// `vy`, and `state` (laflector-tracker's: rows `occluded` are samples with
/// TrackSample::occluded; rows `coasting`, `tentative`, `deleted` are not
/// people and are left out); any other column is ignored, in any order. A file without a header
/// row is read as `t,track_id,x,y[,vx,vy]`. Rows that do not parse (or hold a
/// non-finite number) are skipped and counted in `skips` (reason "bad row").
/// Throws InputError naming the file when it cannot be opened or lacks a
/// required column.
TrackSet loadTracksCsv(const std::string& path, SkipCounter* skips = nullptr);
TrackSet parseTracksCsv(std::istream& in, const std::string& where, SkipCounter* skips = nullptr);

}  // namespace laflector::analytics
