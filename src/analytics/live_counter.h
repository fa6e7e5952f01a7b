#pragma once
/// @file Zone and line counts one frame at a time, for the live path
/// (TRACKS in, ZONE_COUNTS out): who is inside each zone now and how many
/// crossed each counting line each way since the start.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "analytics/analytics.h"
#include "site/site.h"

namespace laflector::analytics {

/// One person present in a frame (a confirmed or coasting track).
struct LivePerson {
  int64_t id = 0;
  double x_m = 0.0, y_m = 0.0;  ///< site frame [m]
  bool occluded = false;         ///< hidden, at its predicted position (counted all the same)
};

struct LiveCounts {
  double t_s = 0.0;
  int people_total = 0;           ///< people present in the frame
  std::vector<int> zone_counts;   ///< inside each zone now (site order)
  std::vector<int> line_entries;  ///< since the start (site order)
  std::vector<int> line_exits;
};

class LiveCounter {
 public:
  /// Uses options.line_hysteresis_m; a track absent from frames for more
  /// than 60 s (or max_gap_s if longer) is forgotten by the line counters.
  LiveCounter(const site::Site& site, const AnalyticsOptions& options = {});
  /// Feeds the people present at t_s; returns the counts after it.
  const LiveCounts& update(double t_s, const std::vector<LivePerson>& people);
  const LiveCounts& counts() const { return counts_; }

 private:
  const site::Site site_;
  const AnalyticsOptions options_;
  std::vector<LineCounter> lines_;
  std::unordered_map<int64_t, double> last_seen_s_;
  LiveCounts counts_;
};

}  // namespace laflector::analytics
