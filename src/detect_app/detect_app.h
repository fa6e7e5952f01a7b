#pragma once
/// @file The whole job of laflector-detect: per-scan person detections of a
/// recording, for outside tools, as CSV `t,sensor,x,y,score`:
/// t = the scan's stamp on the chosen clock (header by default) in seconds
/// (6 decimals), sensor = the scan's sensor name, x,y = the person in that
/// sensor's own frame [m] (4 decimals), score = the detector's likelihood
/// (4 decimals); one row per detected person, rows in scan order.
///
/// With a background (the default) each sensor's background is first learnt
/// over the whole recording (as laflector-map does) and then held fixed, so
/// the first seconds are not all foreground; --no-background clusters every
/// valid return (a sensor on a moving platform).

#include <iosfwd>
#include <string>
#include <vector>

#include "detection/detection_pipeline.h"

namespace CLI {
class App;
}

namespace laflector::detect_app {

struct DetectArgs {
  std::string input;                 ///< recording (any sensors::openRecording format)
  std::string detector = "heuristic";
  std::string csv;                   ///< output CSV
  std::vector<std::string> topics;   ///< empty = every scan topic
  bool no_background = false;
  std::string options;               ///< DetectorOptions YAML (optional; flags override)
  std::string model;                 ///< learned detectors: model file (default: shipped)
  double min_score = -1.0;           ///< learned detectors: < 0 keeps the options' value
  std::string mount = "leg";         ///< leg | torso
  std::string clock = "header";      ///< header | record
  bool quiet = false;
};

struct DetectSummary {
  std::size_t scans = 0, detections = 0;
  double seconds = 0.0;  ///< wall time of the detection pass (not the background pass)
};

void addDetectFlags(CLI::App& app, DetectArgs& args);
/// Runs the job; prints a one-line summary to `out` unless quiet.
DetectSummary runDetect(const DetectArgs& args, std::ostream& out);

}  // namespace laflector::detect_app
