#pragma once
/// @file Detection-level precision and recall against labelled positions.
///
/// Label frames are the distinct scan stamps of the label file. Detections
/// are grouped into scans by (sensor, t); each scan goes to the label frame
/// nearest in time within time_tolerance_s, and a frame keeps only its nearest
/// scan (other scans are counted, not scored). A label frame without a scan
/// has no detections (its labels are misses). Per frame, detections and
/// labels are paired by a Hungarian assignment (most pairs, then least
/// distance) on Euclidean distance <= threshold_m.
///
/// Leg labels: by default (person mode) labels of one frame closer than
/// merge_legs_within_m are paired greedily, closest pair first, each pair
/// becoming its midpoint, so a detector of people is scored against people;
/// with per_leg every label is scored on its own.
///
/// Partial labels: when labels cover only a region of each scan (the leg
/// labels of two_lasers_walkers are a polygon region), region_radius_m keeps
/// precision honest: a detection farther than that from every label of its
/// frame lies outside the labelled region and is not scored at all (neither
/// TP nor FP; counted in detections_outside_region).
///
/// Time window: only label frames with from_stamp_ns <= stamp < to_stamp_ns
/// are scored (the held-apart test part, eval/held_apart_split.h).
///
/// PeTra error (Guerrero-Higueras et al. 2019), always computed: per label
/// (after merging), the distance to the nearest detection of its scan
/// (any, above min_score; regions do not apply), capped at petra.penalty_m,
/// which is also the error when the scan has no detection.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "eval/petra.h"
#include "eval/types.h"

namespace laflector::eval {

struct DetectionEvalOptions {
  double threshold_m = 0.5;          ///< pairing distance [m]
  double time_tolerance_s = 0.05;    ///< detection scan -> label frame [s]
  bool per_leg = false;              ///< score against individual labels
  double merge_legs_within_m = 0.4;  ///< person mode: pair labels closer than this [m]
  double min_score = -std::numeric_limits<double>::infinity();  ///< drop detections below
  std::string sensor;                ///< only detections of this sensor (empty: all)
  std::string label_tag;             ///< only labels with this tag/frame id (empty: all)
  /// Score only detections within this distance of a label of their frame [m].
  double region_radius_m = std::numeric_limits<double>::infinity();
  int64_t from_stamp_ns = std::numeric_limits<int64_t>::min();  ///< label frames scored from (inclusive)
  int64_t to_stamp_ns = std::numeric_limits<int64_t>::max();    ///< ... to (exclusive)
  PetraOptions petra;                ///< penalty_m = 5.6 m
};

struct DetectionEvalResult {
  int64_t frames = 0;           ///< label frames scored
  int64_t labels = 0;           ///< label positions scored (after merging)
  int64_t detections = 0;       ///< detections in scored scans
  int64_t true_positives = 0;
  int64_t false_positives = 0;
  int64_t misses = 0;
  double precision = 0.0;       ///< NaN without detections
  double recall = 0.0;          ///< NaN without labels
  double f1 = 0.0;
  double mean_error_m = 0.0;    ///< mean distance of true positives (NaN if none)
  int64_t merged_pairs = 0;     ///< label pairs merged into one person
  int64_t frames_without_scan = 0;
  int64_t scans_not_scored = 0; ///< scans off every label frame, or not the nearest
  int64_t detections_outside_region = 0;  ///< farther than region_radius_m from every label
  int64_t frames_outside_window = 0;      ///< label frames outside [from_stamp_ns, to_stamp_ns)
  double petra_mean_m = 0.0;    ///< PeTra error over all labels (NaN without labels)
  double petra_std_m = 0.0;     ///< its population std
  int64_t petra_penalised = 0;  ///< labels whose scan had no detection
};

DetectionEvalResult evaluateDetections(const std::vector<DetectionSample>& detections,
                                       const std::vector<LabelSample>& labels, const DetectionEvalOptions& options);

std::string detectionJson(const DetectionEvalResult& r, const DetectionEvalOptions& o, const std::string& det_source,
                          const std::string& label_source);
std::string detectionTable(const DetectionEvalResult& r, const DetectionEvalOptions& o);

}  // namespace laflector::eval
