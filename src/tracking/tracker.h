#pragma once
/// @file The multi-target tracker: CV motion model per track (Kalman or
/// particle filter), global nearest-neighbour association (Hungarian on
/// Mahalanobis costs, gated), track life cycle tentative -> confirmed ->
/// coasting -> deleted with occlusion reasoning. Site frame, no LCM inside.
///
/// Feed it measurement batches in time order (fusion::ReorderBuffer does
/// that); each batch is one scan of one sensor, or several near-simultaneous
/// scans already merged. Deterministic: same input, same output.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tracking/clutter_map.h"
#include "tracking/static_evidence.h"
#include "tracking/track_filter.h"
#include "tracking/tracker_options.h"
#include "tracking/visibility.h"

namespace laflector::tracking {

/// One person candidate in the site frame.
struct Measurement {
  Eigen::Vector2d z_m{0, 0};                                  ///< position, site frame [m]
  Eigen::Matrix2d R_m2 = Eigen::Matrix2d::Identity() * 0.01;  ///< its covariance [m^2]
  int sensor = 0;            ///< sensor index (< 64)
  double likelihood = 1.0;   ///< person likelihood [0, 1]
  /// A person by shape, not motion: person-shaped and in front of the
  /// empty-site reference (detection::Detection::off_reference), or absorbed
  /// by the learnt background but person-shaped to two sensors at once
  /// (tracker_app, no reference). A track it feeds is confirmed and held
  /// without having moved (no confirm_min_travel_m / hold_min_travel_m).
  /// Rules that judge static structure (the evidence grid: "always there",
  /// "never seen free") must not count a by_shape detection as structure:
  /// with a reference the site was seen empty there, without one two sides
  /// saw a person's shape; a wall is neither.
  bool by_shape = false;
  /// Part of one outline with another cluster of the same scan, right beside
  /// it and nearer to the sensor, no free space between
  /// (detection::Detection::attached); attached_to_m that cluster's centroid
  /// (site frame) [m].
  bool attached = false;
  Eigen::Vector2d attached_to_m{0, 0};
};

/// Everything observed at one instant.
struct MeasurementBatch {
  int64_t stamp_ns = 0;
  /// Sensors whose scans this batch covers: tracks they should have seen and
  /// did not count as missed (asked of the VisibilityOracle).
  std::vector<int> sensors;
  std::vector<Measurement> measurements;
  /// Sensors on a moving platform: the covariance of (x, y, yaw) of the
  /// platform's motion since the previous batch (how unsure the ego-motion
  /// is: a tight scan match adds little, a pose from the motion prior alone
  /// much) and the platform's site position. Each track's predicted
  /// position gets J C J' (J = [I, perp(p - platform_xy)]): the frame the
  /// measurements are placed in moved by that much. Zero: a still frame.
  Eigen::Matrix3d platform_motion_cov = Eigen::Matrix3d::Zero();
  Eigen::Vector2d platform_xy{0, 0};
};

/// Life-cycle states (the values of laflector_lcm::track_t's STATE_*).
/// kCoasting: confirmed, unseen for a while and not known to be hidden (not
/// published as a person). kOccluded: confirmed, unseen, and the last sensor
/// that could tell said something stands between it and the person
/// (furniture or another person): published at its predicted position.
enum class TrackState : int8_t { kTentative = 0, kConfirmed = 1, kCoasting = 2, kDeleted = 3, kOccluded = 4 };
const char* trackStateName(TrackState s);

/// A snapshot of one track.
struct TrackView {
  int64_t id = 0;
  TrackState state = TrackState::kTentative;
  Vector4d x = Vector4d::Zero();   ///< (x, y, vx, vy) site frame [m, m/s]
  Matrix4d P = Matrix4d::Identity();
  int64_t born_ns = 0;
  int64_t last_seen_ns = 0;
  int hits = 0;
  uint64_t sensors_recent = 0;     ///< bit i: sensor i saw it within the last second
  bool held = false;               ///< kept alive as a standing person without detections
  /// Fed by a person-shaped detection (Measurement::by_shape): confirmed and
  /// held without having moved.
  bool by_shape = false;
};

struct TrackerStats {
  int64_t updates = 0;
  int64_t measurements = 0;
  int64_t births = 0;
  int64_t confirmed_ever = 0;      ///< ids that ever reached kConfirmed
  int64_t deleted = 0;
  int64_t duplicates_removed = 0;
  int64_t pass_holds = 0;          ///< detections not fused into a track in a close pass (AssociationOptions::pass_distance_m)
  int64_t merged_updates = 0;      ///< detections fused as two people's merged blob (AssociationOptions::merge_distance_m)
  int64_t stale_batches = 0;       ///< batches older than the tracker's clock (applied at dt = 0)
  int64_t max_concurrent_confirmed = 0;
  int64_t static_support_lost = 0; ///< tracks deleted: their detections sat on static structure
  int64_t recalled = 0;            ///< identities taken back by a newly confirmed track (LifecycleOptions::recall_window_s)
  int64_t clutter_ignored = 0;     ///< weak detections on static clutter left out (LifecycleOptions::weak_clutter_ignored)
};

/// A person the outputs show: seen (confirmed) or hidden (occluded).
inline bool isPublished(TrackState s) { return s == TrackState::kConfirmed || s == TrackState::kOccluded; }

class Tracker {
 public:
  /// @param oracle optional (not owned, must outlive the tracker); without one
  ///   every unseen track counts as in clear view.
  explicit Tracker(const TrackerOptions& options, const VisibilityOracle* oracle = nullptr);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  /// Predicts every track to batch.stamp_ns, associates, updates, and runs
  /// the life cycle.
  void update(const MeasurementBatch& batch);
  /// Every live track (tentative, confirmed, coasting), by id.
  std::vector<TrackView> tracks() const;
  /// Confirmed, occluded and coasting tracks (established), by id; outputs
  /// publish confirmed and occluded ones (isPublished()).
  std::vector<TrackView> confirmedTracks() const;
  /// Tracks deleted by the last update().
  const std::vector<TrackView>& lastDeleted() const;
  const TrackerStats& stats() const;
  int64_t nowNs() const;
  const TrackerOptions& options() const;
  void setOracle(const VisibilityOracle* oracle);
  /// Static clutter (not owned; may be null): tracks born on it must travel
  /// lifecycle.confirm_min_travel_m before they are confirmed.
  void setClutterMap(const ClutterMap* clutter);
  /// The site's evidence grid (not owned; may be null): tracks fed only by
  /// detections on static structure lose their support
  /// (lifecycle.static_support_hits), tracks born in space never seen free
  /// must move before they are confirmed (lifecycle.unseen_free_needs_motion).
  void setStaticEvidence(const StaticEvidence* evidence);
  /// Where people can be hidden (site frame): a track whose predicted
  /// position fails this test is never kOccluded (a person who walked out
  /// through a door is behind the walls, not hidden in the site). Empty: everywhere.
  void setInsideSite(std::function<bool(const Eigen::Vector2d&)> inside);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laflector::tracking
