#pragma once
/// @file The cost landscape of a sensor's pose with the others held where
/// they are: every pose the walls fit about as well as the best is a
/// hypothesis (the pairwise candidates, and a profile along the direction the
/// walls leave weak), and the people seen together decide among them. A
/// hypothesis may move a group of sensors rigidly (all free ones against the
/// pinned one: two sensors placed consistently with each other, both on the
/// wrong side of a corridor). Internal to the calibrator.

#include <memory>
#include <vector>

#include "calibration/calibrator.h"

namespace laflector::calibration {

/// Scores placements against the placed sensors.
class JointScorer {
 public:
  JointScorer(const std::vector<std::unique_ptr<SensorModel>>& models, const CalibrationOptions& options);
  /// Static match of one pair in coarse points (matches minus conflicts), m at T_site_m, j at T_site_j.
  double pairStaticPoints(int m, const geometry::Pose2& T_site_m, int j, const geometry::Pose2& T_site_j) const;
  PeopleEvidence pairPeople(int m, const geometry::Pose2& T_site_m, int j, const geometry::Pose2& T_site_j) const;

  struct Eval {
    MatchCounts walls;
    PeopleEvidence people;
  };
  /// The terms between the `moving` sensors, moved by G (T' = G * T), and the
  /// placed sensors that do not move.
  Eval evaluate(const std::vector<bool>& moving, const geometry::Pose2& G, const std::vector<geometry::Pose2>& T_site,
                const std::vector<bool>& placed, bool with_people = true) const;
  const SensorModel& model(int j) const { return *models_[static_cast<std::size_t>(j)]; }

 private:
  const std::vector<std::unique_ptr<SensorModel>>& models_;
  const CalibrationOptions& o_;
  std::vector<std::vector<Eigen::Vector2d>> sub_, sub_normals_;
};

/// The walls' information over a sensor's static normals (sensor frame):
/// the unit direction they constrain least and min/max eigenvalue ratio.
void wallsWeakDirection(const StaticEnvironment& env, Eigen::Vector2d* direction, double* ratio);

struct SensorLandscape {
  std::vector<PoseHypothesis> hypotheses;  ///< poses of the reference sensor; [0] is where it is
  int winner = 0;                          ///< the hypothesis to keep
  bool ambiguous = false;                  ///< another distinct hypothesis is not ruled out
  double spread_m = 0.0, spread_rad = 0.0; ///< from the winner to any hypothesis not ruled out
  /// The move that takes the group to the winner (T' = G * T).
  geometry::Pose2 G_winner;
};

/// Assesses moving the `moving` sensors rigidly, expressed as poses of the
/// reference sensor j (one of them): where it is, every pose in `candidates`
/// (site frame) and a profile along j's weak wall direction.
SensorLandscape assessLandscape(const JointScorer& scorer, const std::vector<bool>& moving, int j,
                                const std::vector<geometry::Pose2>& T_site, const std::vector<bool>& placed,
                                const std::vector<geometry::Pose2>& candidates, const CalibrationOptions& options);

}  // namespace laflector::calibration
