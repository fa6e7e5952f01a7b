#pragma once
/// @file Localization in the site's map: each scan is aligned with MRPT's
/// ICP against the map's occupied cells, from a prior given by the
/// platform's motion (wheel odometry, else scan matching, else constant
/// velocity). Quality = the fraction of the scan's returns that land within
/// match_distance_m of the map's static structure (people and furniture
/// moved since the map was made lower it). When the start pose is unknown
/// (no initial_pose), or localization was lost, a global search over the
/// map's free space (a likelihood field, every free cell at every heading,
/// the best candidates refined by ICP) finds the pose. Below min_quality
/// for lost_after_s the pose is LOST (kLost), never a silent guess.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mapping/static_map.h"
#include "platform/pose_provider.h"

namespace laflector::platform {

struct MapLocalizationOptions {
  double match_distance_m = 0.15;   ///< a return within this of the map's structure is explained [m]
  double min_quality = 0.45;        ///< fewer explained returns: the match is not trusted
  double lost_after_s = 2.0;        ///< untrusted this long: LOST [s]
  double relocalize_period_s = 1.0; ///< while lost (or not yet found), a global search this often [s]
  double global_step_m = 0.25;      ///< global search: position step [m]
  double global_yaw_step_deg = 4.0; ///< global search: heading step [deg]
  int global_refine = 12;           ///< best candidates refined by ICP
  double global_min_quality = 0.6;  ///< a global search result is accepted at this quality
  double icp_threshold_m = 0.6;     ///< ICP: first correspondence distance [m]
  double max_correction_m = 0.6;    ///< a tracked match may move the prior by this much [m]
  double max_correction_deg = 15.0;
  int max_points = 360;             ///< scan points used (evenly thinned)
};

class MapLocalizationProvider : public PoseProvider {
 public:
  /// `motion`: where the prior comes from (odometry or scan matching); nullptr: constant velocity.
  MapLocalizationProvider(const mapping::StaticMap& map, MapLocalizationOptions options,
                          std::optional<geometry::Pose2> initial_pose, std::unique_ptr<PoseProvider> motion);
  ~MapLocalizationProvider() override;
  void addOdometry(const sensors::OdometrySample& sample) override;
  void addScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& T_platform_sensor) override;
  PlatformPose poseAt(int64_t stamp_ns) override;
  std::string describe() const override;

  /// Quality of `points` (platform frame) at `pose` (site frame) [0, 1].
  double quality(const std::vector<Eigen::Vector2d>& points, const geometry::Pose2& pose) const;
  /// The global search alone (tests, benchmarks): best pose and its quality.
  std::pair<geometry::Pose2, double> globalSearch(const std::vector<Eigen::Vector2d>& points) const;

  const std::vector<QualitySecond>& qualityPerSecond() const { return seconds_; }
  const std::vector<QualitySecond>* qualitySeconds() const override { return &seconds_; }
  bool lost() const { return lost_; }
  int64_t globalSearches() const { return global_searches_; }
  int64_t lostEvents() const { return lost_events_; }
  /// Thread CPU time of each scan's localization [ms].
  const std::vector<double>& cpuMs() const { return cpu_ms_; }

 private:
  struct Impl;
  const MapLocalizationOptions options_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<PoseProvider> motion_;
  std::optional<geometry::Pose2> initial_;
  std::vector<std::pair<int64_t, geometry::Pose2>> trajectory_;  ///< last poses (short)
  bool found_ = false;      ///< a pose in the map is known
  bool lost_ = false;
  int64_t last_good_ns_ = 0;
  int64_t last_search_ns_ = INT64_MIN;
  int64_t global_searches_ = 0, lost_events_ = 0;
  double last_quality_ = -1.0;
  std::vector<QualitySecond> seconds_;
  std::vector<double> cpu_ms_;
};

}  // namespace laflector::platform
