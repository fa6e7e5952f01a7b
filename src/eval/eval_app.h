#pragma once
/// @file The whole job of laflector-eval, so tests can run it in-process.

#include <iosfwd>
#include <string>

#include "eval/detection_eval.h"
#include "eval/evaluate.h"

namespace CLI {
class App;
}

namespace laflector::eval {

struct EvalAppArgs {
  std::string gt;            ///< GT CSV, or an LCM log with GROUND_TRUTH
  std::string tracks;        ///< tracks CSV, or an LCM log with TRACKS
  std::string json;          ///< JSON summary out (optional)
  std::string png;           ///< error-over-time plot out (optional)
  std::string detections;    ///< detections CSV (detection mode)
  std::string labels;        ///< labels CSV (detection mode)
  std::string gt_labels;     ///< a label CSV (scan_stamp_ns,id,x,y) as the ground truth
  std::string platform_poses;  ///< t,x,y,yaw_rad: score tracks in the platform frame
  std::string track_channel = "TRACKS";
  std::string gt_channel = "GROUND_TRUTH";
  std::string track_states = "confirmed,occluded";  ///< the people laflector-tracker publishes
  bool quiet = false;        ///< no table on stdout
  EvalOptions options;             ///< threshold and time tolerance also serve detection mode
  DetectionEvalOptions detection;  ///< sensor, label tag, per-leg, merging, min score, region
  /// Detection mode: score only this part of the label file's held-apart
  /// split (train | test | all; eval/held_apart_split.h).
  std::string held_apart = "all";
};

/// Registers every flag of laflector-eval on `app`.
void addEvalFlags(CLI::App& app, EvalAppArgs& args);

/// Reads the inputs, scores, prints the table to `out`, writes JSON/PNG.
/// Throws laflector::Error on bad input. Returns the process exit code (0).
int runEvalApp(const EvalAppArgs& args, std::ostream& out);

}  // namespace laflector::eval
