#pragma once
/// @file The leg_detector approach: an OpenCV random forest (cv::ml::RTrees)
/// scores each cluster from its geometric features (cluster_features.h) as
/// part of a person (one leg, both legs together, or a torso); person parts
/// are then grouped into people as LaFlector's heuristic pairs legs.
///
/// The forest is a regression forest on 0/1 targets, so a cluster's score is
/// the mean of the trees' outputs: the fraction of positive training samples
/// in the leaves it falls into, a person probability in [0, 1].

#include <memory>
#include <string>
#include <vector>

#include "detection/cluster_features.h"
#include "detection/person_detector.h"

namespace laflector::detection {

struct TreesTrainOptions {
  int max_trees = 30;         ///< forest size
  int max_depth = 10;         ///< per tree
  int min_sample_count = 20;  ///< samples a node needs to be split
  int active_vars = 0;        ///< features tried per split (0 = sqrt of the count)
  /// Negatives are weighted down to this many per positive at most (the
  /// data hold far more walls than legs).
  double max_negatives_per_positive = 4.0;
  uint64_t seed = 1;          ///< OpenCV RNG seed (training is deterministic)
};

struct TreesTrainSummary {
  std::size_t samples = 0, positives = 0, negatives = 0;
  double train_error = 0.0;  ///< fraction misclassified at 0.5 on the training samples
};

/// Trains a forest on feature rows `x` with labels `y` (1 person part, 0 not)
/// and saves it to `path` (OpenCV FileStorage: .yml, .yml.gz, .xml).
/// Throws InputError on empty or one-class data, or when `path` cannot be written.
TreesTrainSummary trainTreesModel(const std::vector<ClusterFeatures>& x, const std::vector<int>& y,
                                  const TreesTrainOptions& options, const std::string& path);

class TreesDetector : public PersonDetector {
 public:
  /// Loads options.model (or defaultModelPath("trees")). A missing, corrupt
  /// or mismatched model (not a trained forest on kClusterFeatureCount
  /// features) is a ConfigError naming the file.
  explicit TreesDetector(const LearnedDetectorOptions& options, HeuristicOptions grouping = {});
  ~TreesDetector() override;
  std::string name() const override { return "trees"; }
  std::vector<Detection> detect(const std::vector<Cluster>& clusters, const DetectorContext& context) override;

  /// Person-part probability of each cluster (same order).
  std::vector<double> clusterScores(const std::vector<Cluster>& clusters, const sensors::Scan& scan) const;
  const std::string& modelPath() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LearnedDetectorOptions options_;
  HeuristicOptions grouping_;
  std::string path_;
};

}  // namespace laflector::detection
