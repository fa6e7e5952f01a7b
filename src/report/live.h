#pragma once
/// @file Live analytics over LCM: TRACKS (laflector_lcm.tracks_t) in,
/// ZONE_COUNTS (laflector_lcm.zone_counts_t) out after every TRACKS message.
/// Confirmed and occluded tracks count as people; tentative, coasting and deleted do not.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analytics/live_counter.h"
#include "analytics/tracks.h"
#include "site/site.h"

namespace lcm {
class LCM;
}
namespace laflector_lcm {
class tracks_t;
}

namespace laflector::report {

/// A person of a TRACKS message (site frame).
struct TrackedPerson {
  int64_t id = 0;
  double x_m = 0, y_m = 0, vx_mps = 0, vy_mps = 0;
  int8_t state = 0;  ///< track_t::STATE_* (confirmed or occluded)
  bool occluded = false;  ///< STATE_OCCLUDED: hidden, at its predicted position
};

/// The people of a TRACKS message: its confirmed and occluded tracks with a
/// finite position, in message order (a non-finite velocity reads 0); a
/// coasting track (unseen in clear view, or hidden too long) is nobody. False,
/// and no people, when ntracks does not match the array. The ids of
/// confirmed/occluded tracks left out for a non-finite position go to
/// `non_finite` when given.
bool trackedPeople(const laflector_lcm::tracks_t& msg, std::vector<TrackedPerson>& people,
                   std::vector<int64_t>* non_finite = nullptr);

class LiveZoneCounts {
 public:
  /// Subscribes `tracks_channel` on `lcm` (which must outlive this object).
  LiveZoneCounts(lcm::LCM& lcm, const site::Site& site, const analytics::AnalyticsOptions& options = {},
                 std::string tracks_channel = "TRACKS", std::string counts_channel = "ZONE_COUNTS");
  ~LiveZoneCounts();
  LiveZoneCounts(const LiveZoneCounts&) = delete;
  LiveZoneCounts& operator=(const LiveZoneCounts&) = delete;

  int64_t messages() const;   ///< TRACKS messages handled
  int64_t published() const;  ///< ZONE_COUNTS messages sent
  const analytics::LiveCounts& counts() const;
  const SkipCounter& skips() const;
  /// Called after each TRACKS message with its utime, the people counted
  /// (with their velocities) and the counts (e.g. to feed a database).
  using UpdateFn = std::function<void(int64_t utime, const std::vector<analytics::LivePerson>& people,
                                      const std::vector<std::pair<double, double>>& velocities,
                                      const analytics::LiveCounts& counts)>;
  void setOnUpdate(UpdateFn fn);
  /// Every person sample seen so far (for a report at the end of a live run).
  analytics::TrackSet tracks();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laflector::report
