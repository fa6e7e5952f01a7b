#pragma once
/// @file Training data of the occupancy-image network: per scan, the input
/// image (detection::cnnInputImage, exactly what CnnDetector draws without a
/// background model) and a target mask of leg discs, from the labelled real
/// recordings (both splits, marked) and simulated scenes (train only).
///
/// Files in the output folder (read by scripts/train_cnn.py):
/// - inputs.bits, targets.bits: N images of H x W pixels, each packed 8
///   pixels per byte, most significant bit first, row-major (numpy's
///   packbits), one image after the other;
/// - index.csv: `i,source,sensor,stamp_ns,split,legs,window` per image, and
///   the image size in `size.txt` (`H W resolution_m`).
///
/// Targets: discs of leg_radius_m at each leg. Leg labels are used as
/// given; a person label (person_following_outdoor) gives legs as the
/// centroids, moved back by 3 cm along the ray as the heuristic does, of the
/// clusters within person_leg_search_m of it; simulated legs are the true
/// leg circles that at least one beam hits.

#include <cstdint>
#include <string>
#include <vector>

#include "detection/cnn_options.h"

namespace laflector::cnn_data {

struct ExportOptions {
  std::string data_dir;  ///< ../shared/data (the labelled recordings)
  std::string out_dir;
  detection::CnnOptions cnn;       ///< image options and drawing, as the detector uses them
  double leg_radius_m = 0.10;      ///< target disc radius [m]
  double person_leg_search_m = 0.40;
  double leg_center_offset_m = 0.03;
  /// Simulated scenes: these scenarios, runs 1..sim_runs, every sim_stride-th scan
  /// of each leg-height sensor; empty = no simulated data.
  std::vector<std::string> sim_scenarios = {"single", "two", "crossing", "behind", "multi", "crowd", "standing"};
  int sim_runs = 2;
  int sim_stride = 4;
  bool quiet = false;
};

struct ExportSummary {
  int64_t images = 0;
  int64_t train = 0, test = 0;
  int64_t skipped_no_legs = 0;  ///< person labels without any cluster near them
  std::string text;             ///< per source and split, one line each
};

ExportSummary exportTrainingData(const ExportOptions& options);

}  // namespace laflector::cnn_data
