#pragma once
/// @file Extrinsic calibration of several static 2D LiDARs into one site
/// frame: per-sensor static environment and distance field, a global pairwise
/// search (static surfaces, and people seen by two sensors), a spanning tree
/// of the best pairs for the initial guess, and a joint Ceres refinement of
/// all poses with a quality report.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/correlative_search.h"
#include "calibration/likelihood_field.h"
#include "calibration/people.h"
#include "calibration/static_environment.h"
#include "geometry/pose2.h"
#include "sensors/scan.h"

namespace laflector::calibration {

/// All scans of one sensor over the calibration recording.
struct SensorRecording {
  std::string sensor;
  std::vector<sensors::Scan> scans;
};

struct RefineOptions {
  /// Scale of a static point residual [m]; the covariance assumes it.
  double point_sigma_m = 0.02;
  /// Cauchy loss scale, in units of the residual's sigma.
  double point_loss_scale = 2.0;
  /// A point joins another sensor's term only where that sensor's static beam
  /// at the point's bearing ends within this of the point (it sees the same
  /// surface there): first outer round, then halved down to the minimum [m].
  double visibility_gate_m = 0.4;
  double min_visibility_gate_m = 0.1;
  int outer_iterations = 4;
  int max_points_per_sensor = 1500;
  /// Least scale of a centroid pair residual [m]: each round raises it to the
  /// RMS of the gated pairs, used by the next round and the covariance
  /// (measured on sim_lab: 8-10 cm with single legs, which is why this was
  /// 5 cm; with the two-leg pairs of people_min_legs 1-2 cm on the hard
  /// layouts, 4.6 cm on sim_lab with its torso-height sensor). The Cauchy
  /// knee stays at people_loss_scale * this, in metres.
  double people_sigma_m = 0.015;
  int min_people_pairs_for_sigma = 30;  ///< fewer gated pairs: keep the scale
  double people_loss_scale = 2.0;  ///< Cauchy scale in units of people_sigma_m
  double people_gate_m = 0.4;      ///< pairs farther apart than this are outliers (first round) [m]
  double min_people_gate_m = 0.2;
  int max_people_pairs = 3000;     ///< per sensor pair (evenly subsampled)
  /// Centroid pairs only where a sensor at leg height (two legs in at least
  /// two_leg_sensor_share of its samples) saw two legs (see
  /// timeAlignedPairs()), for sensor pairs with at least min_two_leg_pairs
  /// of them (else every pair); 1: every pair. A single leg is up to a
  /// stride and a hip from the body centre.
  int people_min_legs = 2;
  double two_leg_sensor_share = 0.3;
  int min_two_leg_pairs = 50;
  int max_iterations = 100;        ///< Ceres iterations per outer round
};

struct QualityOptions {
  double max_sigma_xy_m = 0.01;      ///< 1-sigma position bound of a well-constrained pose [m]
  double max_sigma_yaw_deg = 0.2;    ///< 1-sigma yaw bound [deg]
  double overlap_distance_m = 0.1;   ///< a point within this of another sensor's surface overlaps [m]
};

/// The cost landscape of each sensor's pose (issue 18): every pose the walls
/// fit nearly as well as the best (a corridor's mirror, a copy slid along
/// it) is kept as a hypothesis, and the people seen by two sensors at the
/// same time decide among them.
struct LandscapeOptions {
  /// A hypothesis fits the walls as well as the best when its static points
  /// lying in another sensor's free space (both ways, over all other
  /// sensors) exceed the fewest any hypothesis has by at most this ...
  int margin_conflicts = 20;
  /// ... and the surface it matches is at least this many coarse points and
  /// this share of the most any hypothesis matches (more overlap is not
  /// more right: a corridor's mirror may overlap more than the truth).
  double min_matched_points = 30.0;
  double min_matched_share = 0.25;
  /// People: a hypothesis counts its agreeing samples minus this much per
  /// sample put where another sensor saw nobody (see PeopleEvidence) ...
  double people_miss_weight = 0.2;
  /// ... and is ruled out when the best count beats it by this many, the
  /// best agreeing in at least this many samples.
  int min_people_agree = 15;
  /// Ranked pairwise static candidates per other sensor tried.
  int pair_hypotheses = 40;
  /// When the walls' normals leave a direction weak (min/max eigenvalue of
  /// sum n n^T below this), the score is profiled along it ...
  double slide_ratio = 0.2;
  double profile_step_m = 0.2;  ///< ... at this step ...
  double profile_max_m = 25.0;  ///< ... up to this far either way [m]
  /// The hypotheses the people favour most and those the walls favour
  /// most (this many each) are hill-climbed on the walls' score before they
  /// are judged, from this step, halved this many times.
  int refine_hypotheses = 6;
  double refine_step_m = 0.1;
  double refine_step_deg = 1.0;
  int refine_levels = 4;
  double distinct_m = 0.5;      ///< hypotheses this close (and distinct_deg) are one
  double distinct_deg = 8.0;
  int max_switches = 4;         ///< re-placements of sensors the people moved
  /// Symmetries of each placed sensor's own view (its static points
  /// matched against themselves, identity left out) that move the other
  /// sensors to more hypotheses: at most this many per sensor, scoring at
  /// least this share of the identity's score.
  int self_symmetries = 6;
  double min_symmetry_score = 0.3;
  /// The chosen pose is contradicted by people when at least this many of
  /// its samples are expected in other views and fewer than this share agree.
  int contradict_expected = 60;
  double contradict_rate = 0.1;
};

struct CalibrationOptions {
  StaticEnvironmentOptions environment;
  LikelihoodFieldOptions field;
  CorrelativeSearchOptions search;
  PeopleOptions people;
  RefineOptions refine;
  QualityOptions quality;
  LandscapeOptions landscape;
  bool use_people = true;
  /// Model that fixes the frame (gauge); empty = the first. A floor plan is
  /// a model without beams (see floorPlanModel()) pinned this way.
  std::string pinned_sensor;
  geometry::Pose2 pinned_pose;       ///< the pinned sensor's pose in the site frame
  /// Ranked static candidates per sensor pair tried in the initial guess.
  int hypotheses_per_pair = 6;
  /// People agreement adds up to this to a pair's score (a good static match
  /// scores ~0.5-0.9), reached at people_score_saturation agreeing pairs.
  double people_score_weight = 0.5;
  int people_score_saturation = 50;
};

/// Everything calibration knows about one sensor. Cost functions point into
/// `field`, so keep models at stable addresses while solving.
struct SensorModel {
  std::string sensor;
  StaticEnvironment env;
  LikelihoodField field;
  std::vector<Tracklet> tracks;  ///< moving-cluster tracklets, sensor frame
  PeopleSamples samples;         ///< the tracklets' samples in time order
  int moving_clusters = 0;
};

SensorModel buildSensorModel(const SensorRecording& rec, const CalibrationOptions& options = {});

/// A floor plan (occupied cells in the site frame) as a model without beams:
/// it sees every surface it has. Pin it at the identity to tie the site frame
/// to the plan.
SensorModel floorPlanModel(const std::string& name, const std::vector<Eigen::Vector2d>& occupied_site,
                           const CalibrationOptions& options = {});

/// One pairwise estimate considered for the initial guess.
struct PairEdge {
  int i = 0, j = 0;
  geometry::Pose2 T_i_j;
  geometry::Pose2 T_i_j_people;   ///< people estimate (when people_inliers > 0)
  std::string source;             ///< best single estimate: "static", "people" or "none"
  double static_overlap = 0.0;
  bool static_ambiguous = true;
  int people_inliers = 0;
  bool people_ambiguous = true;
  bool in_tree = false;            ///< the initial guess agrees with this pair's best estimate
};

/// One pose a sensor could have: the chosen one or an alternative.
struct PoseHypothesis {
  geometry::Pose2 T_site_sensor;
  double matched_points = 0.0;    ///< surface matched with the other sensors (coarse points, kernel-weighted)
  int conflicts = 0;              ///< static points in another sensor's free space (both ways)
  PeopleEvidence people;          ///< against every other placed sensor
  bool fits_walls = false;        ///< static score within the margin of the best
  bool ruled_out_by_people = false;
  std::string relation;           ///< to the chosen pose, e.g. "turned 180 deg, 18.2 m away"
};

struct SensorQuality {
  std::string sensor;
  bool pinned = false;
  std::string initial_from;       ///< "pinned", "static", "people", "none"
  double residual_rms_m = -1.0;   ///< RMS distance of its matched static points to the others' surfaces [m]
  int residual_points = 0;
  double overlap_fraction = 0.0;  ///< of its static points lying on another sensor's surface
  int people_pairs = 0;           ///< centroid pairs used
  double people_rms_m = -1.0;     ///< RMS disagreement of those pairs [m]
  bool covariance_ok = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< (x, y, yaw) [m^2, rad^2]
  double sigma_xy_m = -1.0;       ///< sqrt of the largest xy eigenvalue
  double sigma_yaw_rad = -1.0;
  Eigen::Vector2d weak_direction{0, 0};  ///< site-frame direction of sigma_xy
  /// The local figures above from the static terms alone (people left out):
  /// what the walls pin; -1 when the walls alone leave the pose undetermined.
  double walls_sigma_xy_m = -1.0;
  double walls_sigma_yaw_rad = -1.0;
  Eigen::Vector2d walls_weak_direction{0, 0};
  /// People seen by this sensor and another at the same time, at the chosen
  /// pose: agreeing samples out of those expected, and tracklet pairs that
  /// agree throughout (people seen together).
  PeopleEvidence people;
  /// Every other pose the walls fit within the margin (ruled out by people or
  /// not), best static score first; the chosen pose is not among them.
  std::vector<PoseHypothesis> alternatives;
  bool ambiguous = false;          ///< an alternative is not ruled out
  bool people_contradict = false;  ///< the people seen by another sensor do not fit this pose
  std::string people_contradicted_by;
  /// Largest distance and turn between the chosen pose and a hypothesis that
  /// is not ruled out (0 when the pose is unique) [m, rad].
  double landscape_spread_m = 0.0;
  double landscape_spread_rad = 0.0;
  /// What to record to fix an ambiguous or weak pose (empty when fine).
  std::string advice;
  bool well_constrained = false;
  /// "pinned", "ok", "ambiguous" (another pose fits nearly as well), "weak"
  /// (sigma above the bounds) or "unplaced" (no shared view).
  std::string verdict;
  std::string warning;            ///< empty when well constrained
};

struct CalibrationResult {
  std::vector<std::string> sensors;
  std::vector<geometry::Pose2> T_site_sensor;  ///< refined
  std::vector<geometry::Pose2> initial;        ///< from the spanning tree
  std::vector<SensorQuality> quality;
  std::vector<PairEdge> edges;
  bool converged = false;         ///< Ceres reported convergence in the last round
  bool usable = false;            ///< Ceres Summary::IsSolutionUsable()
  std::string solver_summary;     ///< Ceres BriefReport of the last round
  int iterations = 0;             ///< Ceres iterations over all rounds
  double people_sigma_m = 0.0;    ///< the people pairs' residual scale the last round used [m]
};

/// Calibrates all sensors. Never throws for a poor result (see quality);
/// throws InputError when a sensor has no usable scan.
CalibrationResult calibrate(const std::vector<SensorRecording>& recordings, const CalibrationOptions& options = {},
                            std::vector<std::unique_ptr<SensorModel>>* models_out = nullptr);

/// Same, from prepared models.
CalibrationResult calibrateModels(const std::vector<std::unique_ptr<SensorModel>>& models,
                                  const CalibrationOptions& options = {});

/// Joint refinement only, from given initial poses; sensors with fixed[k]
/// stay where they are (at least one must be, for the gauge). Used by
/// calibrateModels() and to recalibrate one bumped sensor in place.
CalibrationResult refinePoses(const std::vector<std::unique_ptr<SensorModel>>& models,
                              const std::vector<geometry::Pose2>& initial, const std::vector<bool>& fixed,
                              const CalibrationOptions& options = {});

}  // namespace laflector::calibration
