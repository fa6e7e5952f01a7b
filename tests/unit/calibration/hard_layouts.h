#pragma once
// Simulated sites where the static geometry alone cannot decide a sensor's
// pose (issue 18): long corridors (mirror pose, sliding along the axis), open
// halls with a few pillars, a room with a 180-degree symmetry and sensors that
// share little structure. Three LiDARs, no prior poses, three people walking
// for 40 s; deterministic given (layout, run, walks).

#include <string>
#include <vector>

#include "calibration/calibrator.h"
#include "sim/scenario.h"

namespace laflector::calibration::hard {

enum class Walks {
  kRandom,   ///< each person walks between random free points of the site
  kBetween,  ///< people walk from one sensor to the next (what the report asks for)
};

/// Layout names: corridor_22, corridor_16, hall_24, hall_18, mirror_room, little_shared.
const std::vector<std::string>& layoutNames();

/// Run 1..N of a layout: the sensors' yaws and offsets and the walks change with the run.
sim::Scenario makeHardLayout(const std::string& name, int run, Walks walks);

/// Per-sensor outcome of calibrating one layout against its true poses
/// (relative to the first sensor, which is pinned at its true pose).
struct SensorOutcome {
  std::string sensor;
  double error_m = 0.0;
  double error_deg = 0.0;
  bool well_constrained = false;
  std::string verdict;  ///< SensorQuality::verdict
};

struct LayoutOutcome {
  std::string layout;
  int run = 0;
  Walks walks = Walks::kRandom;
  std::vector<SensorOutcome> sensors;  ///< every sensor but the pinned one
  CalibrationResult result;
  double cpu_s = 0.0;                  ///< CPU time of simulate + calibrate
};

/// Simulates the layout and calibrates it (first sensor pinned at its true pose).
LayoutOutcome runHardLayout(const std::string& name, int run, Walks walks, const CalibrationOptions& options = {});

}  // namespace laflector::calibration::hard
