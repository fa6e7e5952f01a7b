#include "detection/trees_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "common/error.h"
#include "detection/leg_pairing.h"

namespace laflector::detection {

namespace {

cv::Mat toMat(const std::vector<ClusterFeatures>& x) {
  cv::Mat m(static_cast<int>(x.size()), kClusterFeatureCount, CV_32F);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int j = 0; j < kClusterFeatureCount; ++j) m.at<float>(static_cast<int>(i), j) = x[i][static_cast<std::size_t>(j)];
  return m;
}

}  // namespace

TreesTrainSummary trainTreesModel(const std::vector<ClusterFeatures>& x, const std::vector<int>& y,
                                  const TreesTrainOptions& o, const std::string& path) {
  if (x.empty() || x.size() != y.size()) throw InputError("trees training: no samples (or labels do not match)");
  TreesTrainSummary s;
  s.samples = x.size();
  for (int v : y) (v ? s.positives : s.negatives)++;
  if (s.positives == 0 || s.negatives == 0) throw InputError("trees training: needs both positive and negative samples");
  cv::theRNG().state = o.seed;
  cv::Mat samples = toMat(x), responses(static_cast<int>(y.size()), 1, CV_32F);
  for (std::size_t i = 0; i < y.size(); ++i) responses.at<float>(static_cast<int>(i)) = y[i] ? 1.0f : 0.0f;
  // Balance: negatives weighted so they count as at most
  // max_negatives_per_positive per positive.
  const double neg_w = std::min(1.0, o.max_negatives_per_positive * static_cast<double>(s.positives) /
                                         static_cast<double>(s.negatives));
  cv::Mat weights(static_cast<int>(y.size()), 1, CV_32F);
  for (std::size_t i = 0; i < y.size(); ++i) weights.at<float>(static_cast<int>(i)) = y[i] ? 1.0f : static_cast<float>(neg_w);
  auto data = cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses, cv::noArray(), cv::noArray(), weights);
  auto forest = cv::ml::RTrees::create();
  forest->setMaxDepth(o.max_depth);
  forest->setMinSampleCount(o.min_sample_count);
  forest->setRegressionAccuracy(0.0f);
  forest->setUseSurrogates(false);
  forest->setCalculateVarImportance(false);
  forest->setActiveVarCount(o.active_vars);
  forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, o.max_trees, 0.0));
  if (!forest->train(data)) throw InputError("trees training: OpenCV RTrees::train failed");
  cv::Mat pred;
  forest->predict(samples, pred);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < y.size(); ++i) wrong += (pred.at<float>(static_cast<int>(i)) >= 0.5f) != (y[i] != 0);
  s.train_error = static_cast<double>(wrong) / static_cast<double>(y.size());
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  try {
    forest->save(path);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write the trees model (" + e.what() + ")");
  }
  if (!std::filesystem::exists(path)) throw InputError(path + ": cannot write the trees model");
  return s;
}

struct TreesDetector::Impl {
  cv::Ptr<cv::ml::RTrees> forest;
};

TreesDetector::TreesDetector(const LearnedDetectorOptions& options, HeuristicOptions grouping)
    : impl_(std::make_unique<Impl>()), options_(options), grouping_(grouping) {
  options_.validate("detector 'trees'");
  grouping_.validate("detector 'trees'");
  path_ = options_.model.empty() ? defaultModelPath("trees") : options_.model;
  const std::string what = "detector 'trees': model '" + path_ + "'";
  if (!std::filesystem::is_regular_file(path_))
    throw ConfigError(what + " not found (train one with laflector-train --detector trees, or set `model`)");
  try {
    impl_->forest = cv::Algorithm::load<cv::ml::RTrees>(path_);
  } catch (const cv::Exception& e) {
    throw ConfigError(what + " is not a readable OpenCV RTrees model: " + e.what());
  }
  if (!impl_->forest || !impl_->forest->isTrained() || impl_->forest->getRoots().empty())
    throw ConfigError(what + " is not a trained OpenCV RTrees model");
  if (impl_->forest->getVarCount() != kClusterFeatureCount)
    throw ConfigError(what + " expects " + std::to_string(impl_->forest->getVarCount()) + " features, this build computes " +
                      std::to_string(static_cast<int>(kClusterFeatureCount)));
}

TreesDetector::~TreesDetector() = default;

std::vector<double> TreesDetector::clusterScores(const std::vector<Cluster>& clusters, const sensors::Scan& scan) const {
  std::vector<double> out(clusters.size(), 0.0);
  if (clusters.empty()) return out;
  const cv::Mat samples = toMat(computeClusterFeatures(clusters, scan));
  cv::Mat pred;
  impl_->forest->predict(samples, pred);
  for (std::size_t i = 0; i < clusters.size(); ++i) out[i] = std::clamp(static_cast<double>(pred.at<float>(static_cast<int>(i))), 0.0, 1.0);
  return out;
}

std::vector<Detection> TreesDetector::detect(const std::vector<Cluster>& clusters, const DetectorContext& ctx) {
  std::vector<Detection> out;
  if (!ctx.scan || clusters.empty()) return out;
  const std::vector<double> score = clusterScores(clusters, *ctx.scan);
  const bool torso = ctx.mount == site::MountHeight::kTorso;
  const double offset = torso ? grouping_.torso_center_offset_m : options_.leg_centre_offset_m;
  std::vector<std::size_t> parts;  // clusters scored as a leg (or torso)
  std::vector<Eigen::Vector2d> centres;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    if (score[k] < options_.min_score) continue;
    parts.push_back(k);
    centres.push_back(movedAlongRay(clusters[k].centroid, offset));
  }
  auto single = [&](std::size_t k) {
    Detection d = clusterDetection(clusters[k], score[k], offset);
    if (!torso) d.covariance += Eigen::Matrix2d::Identity() * 0.1 * 0.1;  // one leg or both: the centre is near
    return d;
  };
  if (torso) {
    for (std::size_t k : parts) out.push_back(single(k));
    return out;
  }
  // Leg height: pair the closest parts within leg_pair_max_m, as the heuristic does.
  std::vector<bool> used;
  for (const auto& [a, b] : pairClosest(centres, grouping_.leg_pair_max_m, used)) {
    const std::size_t ka = parts[a], kb = parts[b];
    out.push_back(legPairDetection(clusters[ka], clusters[kb], centres[a], centres[b], 0.5 * (score[ka] + score[kb])));
  }
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (!used[i]) out.push_back(single(parts[i]));
  return out;
}

}  // namespace laflector::detection
