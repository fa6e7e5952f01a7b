// makePersonDetector: the one place that maps a detector name to its class.
#include <cmath>

#include "common/data_path.h"
#include "common/error.h"
#include "detection/cnn_detector.h"
#include "detection/person_detector.h"
#include "detection/trees_detector.h"

namespace laflector::detection {

void LearnedDetectorOptions::validate(const std::string& where) const {
  if (!(min_score >= 0.0 && min_score <= 1.0)) throw ConfigError(where + ": min_score must be in [0, 1]");
  if (!(std::abs(leg_centre_offset_m) <= 0.5)) throw ConfigError(where + ": leg_centre_offset_m must be in [-0.5, 0.5]");
}

std::vector<std::string> personDetectorNames() { return {"heuristic", "trees", "cnn"}; }

void checkPersonDetectorName(const std::string& name) {
  for (const auto& n : personDetectorNames())
    if (n == name) return;
  std::string known;
  for (const auto& n : personDetectorNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("unknown person detector '" + name + "' (known: " + known + ")");
}

std::string defaultModelPath(const std::string& name) {
  if (name == "trees") return dataPath("models/trees_legs.yml.gz");
  if (name == "cnn") return dataPath("models/petra_cnn.onnx");
  return "";
}

std::unique_ptr<PersonDetector> makePersonDetector(const std::string& name, const HeuristicOptions& heuristic,
                                                   const LearnedDetectorOptions& learned, const CnnOptions& cnn) {
  checkPersonDetectorName(name);
  learned.validate("detector '" + name + "'");
  if (name == "heuristic") return std::make_unique<HeuristicDetector>(heuristic);
  if (name == "trees") return std::make_unique<TreesDetector>(learned, heuristic);
  // Learned detectors register here: if (name == "x") return makeX(learned);
  if (name == "cnn") return std::make_unique<CnnDetector>(cnn, learned);
  throw ConfigError("person detector '" + name + "' is listed but not built");
}

}  // namespace laflector::detection
