#pragma once
// What the calibration tests on laflector-sim scenes share: free points to
// place sensors and people, the simulator's scans split per sensor with the
// true poses, and a pose's error relative to the first (pinned) sensor.

#include <vector>

#include <Eigen/Core>

#include "calibration/calibrator.h"
#include "geometry/pose2.h"
#include "sim/rng.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "sim/world.h"

namespace laflector::calibration::simtest {

/// A random point of [lo, hi] at least `margin` from every wall and obstacle
/// (the box's centre after 500 misses).
Eigen::Vector2d freePoint(sim::Rng& r, const sim::World& w, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                          double margin);

/// The simulated scans per sensor, in the scenario's sensor order, and the true poses.
struct SimRecordings {
  std::vector<SensorRecording> recordings;
  std::vector<geometry::Pose2> truth;
};
SimRecordings recordingsOf(const sim::Scenario& scenario, const sim::SimOutput& output);

/// Error of estimated pose i against the truth, both relative to sensor 0.
struct PoseError {
  double m = 0.0;
  double deg = 0.0;
};
PoseError relativeError(const std::vector<geometry::Pose2>& estimated, const std::vector<geometry::Pose2>& truth,
                        std::size_t i);

}  // namespace laflector::calibration::simtest
