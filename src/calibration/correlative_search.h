#pragma once
/// @file Global search for the relative pose of two sensors from their static
/// environments, without any prior: a correlative search over (x, y, yaw),
/// coarse level by voting over all yaws, then coarse-to-fine hill climbing of a
/// score that rewards matched surfaces and penalises points the other sensor
/// sees through (free-space conflicts).

#include <vector>

#include "calibration/likelihood_field.h"
#include "calibration/static_environment.h"
#include "geometry/pose2.h"

namespace laflector::calibration {

struct CorrelativeSearchOptions {
  double coarse_point_spacing_m = 0.12;  ///< subsampling of both point sets
  double coarse_resolution_m = 0.15;     ///< translation bin of the vote grid [m]
  double yaw_step_deg = 1.0;             ///< yaw step of the coarse level
  int candidates = 40;                   ///< distinct coarse peaks refined
  double match_sigma_m = 0.06;           ///< score kernel on the distance field [m]
  double free_space_margin_m = 0.3;      ///< a point this far in front of the other's wall is a conflict [m]
  double free_space_weight = 1.0;        ///< penalty per conflicting point (a match scores <= 1)
  double distinct_m = 0.5;               ///< candidates closer than this and distinct_deg are the same
  double distinct_deg = 8.0;
  double ambiguity_ratio = 0.85;         ///< second/best score above this is ambiguous
};

struct PairMatch {
  geometry::Pose2 T_ref_src;       ///< best relative pose
  double score = 0.0;              ///< best score (matches minus conflicts)
  double match_fraction = 0.0;     ///< fraction of both point sets within 0.1 m of the other's surface
  geometry::Pose2 second;          ///< best distinct alternative
  double second_score = 0.0;
  bool ambiguous = false;          ///< second_score > ambiguity_ratio * score
  /// Every refined distinct candidate, best first (pose, score).
  std::vector<std::pair<geometry::Pose2, double>> ranked;
};

/// Score of T_ref_src as used by the search (exposed for tests and for picking
/// among candidates with another cue).
double matchScore(const StaticEnvironment& ref, const LikelihoodField& ref_field, const StaticEnvironment& src,
                  const LikelihoodField& src_field, const geometry::Pose2& T_ref_src,
                  const CorrelativeSearchOptions& options = {});

/// Same on point sets already subsampled with subsamplePoints() (fast, for
/// scoring many hypotheses).
double matchScore(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                  const std::vector<Eigen::Vector2d>& ref_points, const StaticEnvironment& src,
                  const LikelihoodField& src_field, const std::vector<Eigen::Vector2d>& src_points,
                  const geometry::Pose2& T_ref_src, const CorrelativeSearchOptions& options = {});

/// The two parts of that score over both point sets, not normalised: the
/// match kernel summed (how much surface coincides) and the points lying in
/// the other sensor's free space (how much contradicts).
struct MatchCounts {
  double matched = 0.0;
  int conflicts = 0;
};
/// With the points' unit normals (zero = unknown), a point matching the
/// other's surface while the two sensors look at that surface from opposite
/// sides (through a wall) is a conflict too.
MatchCounts matchCounts(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                        const std::vector<Eigen::Vector2d>& ref_points, const StaticEnvironment& src,
                        const LikelihoodField& src_field, const std::vector<Eigen::Vector2d>& src_points,
                        const geometry::Pose2& T_ref_src, const CorrelativeSearchOptions& options = {},
                        const std::vector<Eigen::Vector2d>* ref_normals = nullptr,
                        const std::vector<Eigen::Vector2d>* src_normals = nullptr);

/// One point per voxel of `spacing_m`.
std::vector<Eigen::Vector2d> subsamplePoints(const std::vector<Eigen::Vector2d>& points, double spacing_m);

/// Fraction of both (subsampled) point sets within `distance_m` of the other's surface.
double overlapFraction(const StaticEnvironment& ref, const LikelihoodField& ref_field, const StaticEnvironment& src,
                       const LikelihoodField& src_field, const geometry::Pose2& T_ref_src, double distance_m = 0.1);

PairMatch correlativeSearch(const StaticEnvironment& ref, const LikelihoodField& ref_field,
                            const StaticEnvironment& src, const LikelihoodField& src_field,
                            const CorrelativeSearchOptions& options = {});

}  // namespace laflector::calibration
