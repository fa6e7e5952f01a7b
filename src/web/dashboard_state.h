#pragma once
/// @file What the live dashboard shows, as JSON: the site plan (walls from the
/// site's map, zones, counting lines, sensors) once, and after every TRACKS
/// message the state object that /ws sends and GET /api/state returns:
///   utime, seq, recv_utime  the message's time and update_seq, and the wall
///                           time it was received [us]
///   tracks   [{id, x, y, vx, vy, state}] the people (confirmed and coasting
///            tracks, report::trackedPeople()), site frame [m, m/s]
///   people   how many
///   zones    {zone: people inside now}          (analytics::LiveCounter)
///   dwell    {zone: {now_mean_s, visits, mean_s}} (analytics::LiveDwell)
///   lines    {line: {entries, exits}} since the start (analytics::LiveCounter)
///   sensors  {sensor: state} from STATUS_<sensor>: STARTING, OK, STALE, ERROR,
///            ENDED, BUMPED; NO STATUS before the first, SILENT when the last
///            is older than status_timeout_s
///   sensor_info {sensor: {rate_hz, scans_dropped, last_error, age_s}}
///   skipped  TRACKS messages passed over (malformed, out of order, repeated)
/// No LCM and no network inside: the app feeds decoded messages.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analytics/analytics.h"
#include "analytics/live_counter.h"
#include "analytics/live_dwell.h"
#include "common/skip_counter.h"
#include "site/site.h"

namespace laflector_lcm {
class tracks_t;
class sensor_status_t;
}  // namespace laflector_lcm

namespace laflector::web {

struct DashboardOptions {
  analytics::AnalyticsOptions analytics;  ///< zone grace, line hysteresis, ...
  double history_s = 4 * 3600.0;  ///< span of the occupancy chart [s]
  double history_step_s = 10.0;   ///< one chart point per step: the most people seen in it [s]
  double status_timeout_s = 3.0;  ///< a sensor whose last STATUS is older is SILENT [s, wall clock]
  /// TRACKS time going back further than this is a new run (a replay started
  /// again, a tracker restarted on a recording): the counts start afresh.
  /// Less than this is an out-of-order message, skipped [s].
  double restart_after_backstep_s = 10.0;
};

/// The site plan for the page: {name, walls: {cell_m, runs: [[x0, x1, y]...]},
/// zones: [{name, polygon}], lines: [{name, a, b}], sensors: [{name, x, y, yaw}]}
/// (site frame [m, rad]; a sensor without a pose has x, y, yaw null). Walls
/// are the occupied cells of the site's map (site.map, relative to the site
/// file), one run per row of consecutive cells, x0/x1 the run's outer edges
/// and y the row's centre; none when the site has no map. Throws
/// InputError when the map cannot be read.
nlohmann::json sitePlan(const site::Site& site);

class DashboardState {
 public:
  explicit DashboardState(const site::Site& site, const DashboardOptions& options = {});

  /// Feeds one TRACKS message received at `recv_wall_utime`; false (counted in
  /// skips()) when it is malformed, out of order or repeated.
  bool onTracks(const laflector_lcm::tracks_t& msg, int64_t recv_wall_utime);
  /// Feeds one STATUS_<sensor> message.
  void onStatus(const laflector_lcm::sensor_status_t& msg, int64_t recv_wall_utime);

  /// The state object after the last accepted TRACKS message; sensor states
  /// as of `wall_utime`.
  nlohmann::json state(int64_t wall_utime) const;
  /// The occupancy chart: {step_s, t: [bucket start, s], people: [most in it]}.
  nlohmann::json history() const;
  /// True when history() changed since the last call (a new or higher bucket).
  bool takeHistoryChanged();

  int64_t accepted() const { return accepted_; }
  int64_t restarts() const { return restarts_; }
  const SkipCounter& skips() const { return skips_; }

 private:
  struct SensorSeen {
    bool any = false;
    int8_t state = 0;
    int64_t recv_wall_utime = 0;
    double rate_hz = 0;
    int64_t scans_dropped = 0;
    std::string last_error;
  };
  struct Bucket {
    int64_t index = 0;  ///< floor(t / step)
    int people = 0;
  };
  void reset();

  const site::Site site_;
  const DashboardOptions options_;
  std::optional<analytics::LiveCounter> counter_;  // optional: rebuilt by reset()
  std::optional<analytics::LiveDwell> dwell_;
  SkipCounter skips_{"laflector-web TRACKS"};
  bool any_ = false;
  int64_t last_utime_ = 0, last_seq_ = 0, last_recv_utime_ = 0;
  int64_t accepted_ = 0, restarts_ = 0;
  nlohmann::json tracks_ = nlohmann::json::array();
  std::map<std::string, SensorSeen> sensors_;
  std::deque<Bucket> history_;
  bool history_changed_ = false;
};

}  // namespace laflector::web
