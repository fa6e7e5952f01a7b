#pragma once
/// @file Ego-motion from the scans themselves: each scan is aligned with
/// MRPT's ICP (mrpt::slam::CICP) against a map of its sensor's keyframes (a
/// persistent cell map of the structure seen twice, filled in by the last
/// keyframes; the first scans against each other), starting from a
/// prior: wheel odometry's motion since the last scan when there is
/// odometry (the match then corrects its drift and slip), else a constant
/// velocity. A match that explains too few points is not trusted: the pose
/// follows the prior and the scan is counted.

#include <climits>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/pose_provider.h"

namespace laflector::platform {

struct ScanMatchingOptions {
  /// A new keyframe enters the local map when the platform moved this far
  /// (or turned this much) since the last one.
  double keyframe_distance_m = 0.20;
  double keyframe_angle_deg = 8.0;
  int local_map_keyframes = 10;       ///< keyframes in the local map
  /// Persistent map: every keyframe's points are also counted on a grid of
  /// map_cell_m cells (per sensor); a cell seen in map_min_hits keyframes
  /// keeps the point it was first seen at and stays in the map the scans are
  /// matched with (within map_keep_radius_m of the platform), so structure is
  /// held where it was first seen instead of handed on from keyframe to
  /// keyframe (each hand-on adds the match's error: the drift of scan-to-
  /// recent-keyframes matching). The recent keyframes' points fill in the
  /// cells seen fewer times (what just came into view); a cell hit once, as
  /// a passer-by's legs are, never becomes map. 0 = off (recent keyframes only) [m].
  double map_cell_m = 0.03;
  int map_min_hits = 2;
  double map_keep_radius_m = 40.0;
  double point_spacing_m = 0.04;      ///< scan points closer than this to the last kept one are dropped
  double max_range_m = 30.0;          ///< returns beyond are not matched
  int min_points = 30;                ///< fewer points: no match (prior only)
  /// Keyframe surfaces: consecutive returns closer than densify_gap_m are
  /// joined by points every densify_step_m [m].
  double densify_gap_m = 0.25;
  double densify_step_m = 0.02;
  /// ICP: correspondence distance at the start and where it stops [m],
  /// iterations.
  double icp_threshold_m = 0.5;
  double icp_smallest_threshold_m = 0.03;
  int icp_max_iterations = 60;
  /// A match is trusted when at least this fraction of the scan's points
  /// found a correspondence (CICP goodness), and it moved the prior by no
  /// more than max_correction_m / max_correction_deg.
  double min_goodness = 0.45;
  double max_correction_m = 0.5;
  double max_correction_deg = 15.0;
  /// Without odometry, no trusted match for this long makes the ego-motion
  /// poor (PoseStatus::kPoor, said on stderr and STATUS_): the pose is the
  /// constant-velocity prior's, a guess [s].
  double poor_after_s = 1.0;
  /// How unsure one step's motion is (1 sigma, PlatformPose::step_covariance,
  /// which widens every track's prediction): a trusted match (or the
  /// odometry prior) per step, and the constant-velocity prior alone per
  /// second of the step (the platform's unmeasured speed and turn rate).
  /// person_following_outdoor (never matched) with 0 / 0.5 / 1 m/s (15 deg/s):
  /// 3 identity changes each, mean error 0.071 / 0.074 / 0.079 m.
  double match_sigma_m = 0.02;
  double match_sigma_deg = 0.5;
  double prior_speed_sigma_mps = 0.5;
  double prior_turn_sigma_degps = 15.0;
};

/// One matched scan (for diagnostics and benchmarks).
struct MatchRecord {
  int64_t stamp_ns = 0;
  int sensor = 0;
  bool matched = false;       ///< ICP result used (else the prior)
  double goodness = 0.0;      ///< CICP goodness [0, 1]
  int iterations = 0;
  double cpu_ms = 0.0;        ///< thread CPU time of this scan's match [ms]
  bool poor = false;          ///< ego-motion poor after this scan
};

class ScanMatchingPoseProvider : public PoseProvider {
 public:
  /// `odometry`: optional wheel odometry (its samples arrive through
  /// addOdometry) used as the prior; nullptr: constant-velocity prior.
  ScanMatchingPoseProvider(ScanMatchingOptions options, std::optional<geometry::Pose2> initial_pose,
                           std::unique_ptr<OdometryPoseProvider> odometry = nullptr);
  ~ScanMatchingPoseProvider() override;
  void addOdometry(const sensors::OdometrySample& sample) override;
  void addScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& T_platform_sensor) override;
  PlatformPose poseAt(int64_t stamp_ns) override;
  std::string describe() const override;

  const std::vector<MatchRecord>& records() const { return records_; }
  /// Quality per second: the mean over its scans of the match's goodness
  /// when trusted, 0 when not (the motion was not measured); `lost` = poor.
  const std::vector<QualitySecond>* qualitySeconds() const override { return &seconds_; }
  int64_t matched() const { return matched_; }
  int64_t rejected() const { return rejected_; }

 private:
  struct Impl;
  const ScanMatchingOptions options_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<OdometryPoseProvider> odometry_;
  /// Matched poses, stamp order (the last few; poseAt interpolates between them).
  std::deque<std::pair<int64_t, geometry::Pose2>> trajectory_;
  std::vector<MatchRecord> records_;
  int64_t matched_ = 0, rejected_ = 0;
  geometry::Pose2 initial_;
  int64_t first_ns_ = INT64_MIN, last_trusted_ns_ = INT64_MIN;
  bool poor_ = false;
  Eigen::Matrix3d last_step_cov_ = Eigen::Matrix3d::Zero();
  std::vector<QualitySecond> seconds_;
};

}  // namespace laflector::platform
