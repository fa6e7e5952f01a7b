#pragma once
// Simulate a scenario (src/sim, in memory), track it (the offline job of
// laflector-tracker on the in-memory scans), score it (src/eval).
#include <string>

#include "eval/evaluate.h"
#include "sim/simulate.h"
#include "tracker_app/offline.h"

namespace laflector::tracker_app {

struct ScenarioScore {
  eval::EvalReport report;
  OfflineResult result;
  sim::SimOutput sim;
};

/// duration_s 0 = the scenario's own; model "" = default (kalman).
/// exclude_unseen: laflector-eval --exclude-unseen (people no beam hits are
/// not scored); false: every person is scored (the paper criteria as
/// laflector-eval applies them by default). Sitting people are never scored.
/// The tracks are the default tracks CSV's (smoothed, with occluded rows).
ScenarioScore scoreScenario(const std::string& name, int run, double duration_s = 0.0, const std::string& model = "",
                            bool keep_sim = false, bool exclude_unseen = true, uint64_t seed = 0);

}  // namespace laflector::tracker_app
