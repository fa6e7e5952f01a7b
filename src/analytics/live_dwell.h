#pragma once
/// @file Dwell per zone one frame at a time, for the live path (the
/// dashboard): how long the people inside each zone have been there, and the
/// mean duration of the visits that ended. Visits follow the offline rules
/// (analyze()): leaving a zone for less than zone_exit_grace_s does not end a
/// visit, and visits shorter than zone_min_visit_s are not counted.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "analytics/analytics.h"
#include "analytics/live_counter.h"
#include "site/site.h"

namespace laflector::analytics {

struct LiveZoneDwell {
  int inside_now = 0;            ///< people inside now
  double dwell_now_mean_s = 0;   ///< mean time the people inside now have been in [s] (0 if none)
  int visits_ended = 0;          ///< visits that ended (at least zone_min_visit_s long)
  double dwell_mean_s = 0;       ///< mean duration of the ended visits [s] (0 if none)
};

class LiveDwell {
 public:
  LiveDwell(const site::Site& site, const AnalyticsOptions& options = {});
  /// Feeds the people present at t_s (non-decreasing); returns the dwell per
  /// zone (site order) after it.
  const std::vector<LiveZoneDwell>& update(double t_s, const std::vector<LivePerson>& people);
  const std::vector<LiveZoneDwell>& dwell() const { return out_; }

 private:
  struct Visit {
    double enter_s = 0, last_inside_s = 0;
  };
  const site::Site site_;
  const AnalyticsOptions options_;
  std::vector<std::unordered_map<int64_t, Visit>> open_;  ///< per zone: track id -> open visit
  std::vector<double> ended_total_s_;
  std::vector<LiveZoneDwell> out_;
};

}  // namespace laflector::analytics
