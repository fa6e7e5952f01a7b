#pragma once
/// @file Simulated people: a trajectory of walk/stand/sit phases and a body
/// (torso ellipse at torso height, two leg circles with a walking gait at leg
/// height). Ground truth is the body centre.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/world.h"

namespace laflector::sim {

/// Body dimensions of one person [m].
struct BodySize {
  double torso_a_m = 0.23;       ///< half width across the shoulders/arms (torso ellipse)
  double torso_b_m = 0.13;       ///< half depth front to back
  double leg_radius_m = 0.06;    ///< shin radius at leg height (0.05-0.07)
  double hip_half_width_m = 0.10;///< lateral offset of each leg from the centre
  double stride_m = 1.3;         ///< distance walked per full gait cycle (two steps)
  double hip_height_m = 0.80;    ///< planes below it see legs, above it the torso
  double shoulder_height_m = 1.50;  ///< planes above it see nothing of the person
};

/// One phase of a trajectory; the person moves from p0 at t0 to p1 at t1 at
/// constant velocity (p0 == p1 for stand/sit).
struct Phase {
  enum class Mode { kWalk, kStand, kSit };
  Mode mode = Mode::kWalk;
  double t0_s = 0.0, t1_s = 0.0;  ///< scenario time [s]
  Eigen::Vector2d p0{0, 0}, p1{0, 0};
  double heading_rad = 0.0;       ///< facing direction during the phase
};

/// Builds a trajectory phase by phase. Headings follow the walking direction
/// (and are kept while standing).
class PathBuilder {
 public:
  PathBuilder(const Eigen::Vector2d& start, double t_start_s, double heading_rad = 0.0);
  PathBuilder& walkTo(const Eigen::Vector2d& p, double speed_mps);
  PathBuilder& stand(double duration_s);
  PathBuilder& sit(double duration_s);
  PathBuilder& face(double heading_rad);
  double time() const { return t_; }
  const Eigen::Vector2d& position() const { return p_; }
  std::vector<Phase> build() const { return phases_; }

 private:
  std::vector<Phase> phases_;
  Eigen::Vector2d p_;
  double t_;
  double heading_;
};

/// The body parts of a person at one instant that a scan plane at some height cuts.
struct BodyParts {
  bool present = false;   ///< inside the trajectory's time span
  bool sitting = false;   ///< seated: no part in any scan plane
  Eigen::Vector2d center{0, 0};    ///< ground truth [m]
  Eigen::Vector2d velocity{0, 0};  ///< [m/s]
  double heading_rad = 0.0;
  Ellipse torso;
  Circle legs[2];
};

/// One sample of a recorded trajectory (scenario time). Between samples the
/// centre follows a cubic Hermite curve through the samples with these
/// tangents, so it is exact at every sample and C1 between them.
struct PathSample {
  double t_s = 0.0;
  Eigen::Vector2d p{0, 0};      ///< centre [m]
  Eigen::Vector2d v{0, 0};      ///< tangent (velocity) at the sample [m/s]
  double heading_rad = 0.0;     ///< facing direction (held while slow)
  double walked_m = 0.0;        ///< arc length walked before this sample [m]
};

struct Person {
  int64_t id = 0;
  int64_t group = 0;           ///< people walking together share a group id (0: none)
  BodySize size;
  std::vector<Phase> phases;   ///< consecutive, t1 of one = t0 of the next
  /// A recorded path instead of phases (laflector-sim --trajectories): when
  /// not empty it drives the person and `phases` is ignored. The person
  /// exists for t in [path_from_s, path_until_s] (inclusive), which lies
  /// within the samples' span (samples may reach beyond it so the curve at
  /// the ends is the same as without the cut).
  std::vector<PathSample> path;
  double path_from_s = 0.0, path_until_s = 0.0;
  double sway_amplitude_m = 0.015;  ///< small sway while standing still
  double sway_period_s = 4.0;
  double gait_phase0_rad = 0.0;     ///< gait phase at the start

  double tStart() const { return !path.empty() ? path_from_s : phases.empty() ? 0.0 : phases.front().t0_s; }
  double tEnd() const { return !path.empty() ? path_until_s : phases.empty() ? 0.0 : phases.back().t1_s; }
  /// State at scenario time t [s]; present == false outside [tStart, tEnd)
  /// (a recorded path: outside [tStart, tEnd]).
  BodyParts at(double t_s) const;
  /// Radius of a circle around the centre containing every body part [m].
  double boundingRadius() const;

 private:
  BodyParts atPath(double t_s) const;
};

/// Fills tangents (three-point finite differences, non-uniform times:
/// Catmull-Rom for equal steps; one-sided at the ends), headings (the
/// direction of motion, held while slower than 0.2 m/s) and arc lengths of
/// `samples` (sorted by time, distinct times).
void finishPath(std::vector<PathSample>& samples);
/// Centre and velocity on the Hermite curve of `samples` at t (clamped to
/// the samples' span).
void pathAt(const std::vector<PathSample>& samples, double t_s, Eigen::Vector2d& p, Eigen::Vector2d& v,
            double* heading_rad = nullptr, double* walked_m = nullptr);

}  // namespace laflector::sim
