#pragma once
/// @file The labelled real recordings of ../shared/data as the CNN detector
/// uses them: scans, labels tied to scans by header stamp, the held-apart
/// split of eval/held_apart_split.h (per label file), and the figures a
/// detector reaches on their test part.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "detection/detection_pipeline.h"
#include "sensors/scan.h"

namespace laflector::cnn_data {

struct LabelledRecording {
  std::string name;        ///< "two_lasers_walkers", "person_following_outdoor"
  std::string recording;   ///< path of the bag
  /// true: each label is a person's centre; false: a leg.
  bool person_labels = false;
  /// sensor -> header stamp -> label positions (sensor frame) [m]; sensor ""
  /// applies to every sensor of the recording.
  std::map<std::string, std::map<int64_t, std::vector<Eigen::Vector2d>>> labels;
  /// sensor key (as in labels) -> first stamp of the test part (eval::testStartNs).
  std::map<std::string, int64_t> test_start_ns;

  /// Whether a labelled scan is in the training part.
  bool isTrain(const sensors::Scan& scan) const;

  /// Labels of this scan (header stamp within 2 ms), nullptr when unlabelled.
  const std::vector<Eigen::Vector2d>* labelsOf(const sensors::Scan& scan) const;
};

/// ros1/two_lasers_walkers.bag with its front and back leg labels (60/40 by time span).
LabelledRecording twoLasersWalkers(const std::string& data_dir);
/// ros1/person_following_outdoor.bag.zip with the followed person (50/50 by scans).
LabelledRecording personFollowingOutdoor(const std::string& data_dir);

/// Every scan of a recording (header-stamp clock).
std::vector<sensors::Scan> readScans(const std::string& path);

/// Figures of one detector on the labelled test scans of a recording.
struct HeldOutFigures {
  int64_t scans = 0;            ///< labelled test scans scored
  int64_t labels = 0;           ///< label positions (people after leg merging)
  double precision = 0, recall = 0, f1 = 0;  ///< eval::evaluateDetections, person mode, 0.5 m
  double petra_mean_m = 0, petra_std_m = 0;  ///< nearest detection per label, capped at 5.6 m
  double detected_fraction = 0; ///< labels with a detection within 0.5 m
  double any_detection_fraction = 0;  ///< labelled scans with at least one detection
  /// Person labels: mean of (detection range - label range) and of the
  /// sideways offset over nearest detections within 0.5 m [m].
  double mean_radial_error_m = 0, mean_lateral_error_m = 0;
  double ms_per_scan = 0;       ///< wall time of DetectionPipeline::process
};

/// Runs a DetectionPipeline per sensor over the recording and scores every
/// test_stride-th labelled scan of the test part (train_part: of the training
/// part, for tuning). With a background model every scan is
/// processed (learnt online as the options say); without one only the
/// scored scans (nothing carries over between scans).
HeldOutFigures evaluateHeldOut(const LabelledRecording& rec, const std::vector<sensors::Scan>& scans,
                               const detection::DetectorOptions& options, int test_stride = 1,
                               bool train_part = false);

}  // namespace laflector::cnn_data
