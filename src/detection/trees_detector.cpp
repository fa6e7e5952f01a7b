#include "detection/trees_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "common/error.h"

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

namespace {
Eigen::Vector2d movedBack(const Eigen::Vector2d& p, double offset_m) {
  const double r = p.norm();
  return r > 1e-9 ? Eigen::Vector2d(p * ((r + offset_m) / r)) : p;
}
}  // namespace

std::vector<Detection> TreesDetector::detect(const std::vector<Cluster>& clusters, const DetectorContext& ctx) {
  std::vector<Detection> out;
  if (!ctx.scan || clusters.empty()) return out;
  const std::vector<double> score = clusterScores(clusters, *ctx.scan);
  struct Part {
    std::size_t k;
    Eigen::Vector2d centre;
  };
  std::vector<Part> parts;
  const bool torso = ctx.mount == site::MountHeight::kTorso;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    if (score[k] < options_.min_score) continue;
    const double offset = torso ? grouping_.torso_center_offset_m : options_.leg_centre_offset_m;
    parts.push_back({k, movedBack(clusters[k].centroid, offset)});
  }
  auto single = [&](const Part& p) {
    const Cluster& c = clusters[p.k];
    Detection d;
    d.position_m = p.centre;
    d.covariance = c.covariance;
    if (!torso) d.covariance += Eigen::Matrix2d::Identity() * 0.1 * 0.1;  // one leg or both: the centre is near
    d.width_m = c.width_m;
    d.npoints = c.npoints();
    d.likelihood = score[p.k];
    return d;
  };
  if (torso) {
    for (const Part& p : parts) out.push_back(single(p));
    return out;
  }
  // Leg height: pair the closest parts within leg_pair_max_m, as the heuristic does.
  struct Pair {
    double d;
    std::size_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < parts.size(); ++a)
    for (std::size_t b = a + 1; b < parts.size(); ++b) {
      const double d = (parts[a].centre - parts[b].centre).norm();
      if (d <= grouping_.leg_pair_max_m) pairs.push_back({d, a, b});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  std::vector<bool> used(parts.size(), false);
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    used[p.a] = used[p.b] = true;
    const Cluster& ca = clusters[parts[p.a].k];
    const Cluster& cb = clusters[parts[p.b].k];
    Detection d;
    d.position_m = 0.5 * (parts[p.a].centre + parts[p.b].centre);
    const Eigen::Vector2d half = 0.5 * (parts[p.a].centre - parts[p.b].centre);
    d.covariance = 0.25 * (ca.covariance + cb.covariance) + half * half.transpose();
    d.width_m = std::max({(ca.points.front() - cb.points.back()).norm(), (cb.points.front() - ca.points.back()).norm(),
                          ca.width_m, cb.width_m});
    d.npoints = ca.npoints() + cb.npoints();
    d.likelihood = 0.5 * (score[parts[p.a].k] + score[parts[p.b].k]);
    out.push_back(d);
  }
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (!used[k]) out.push_back(single(parts[k]));
  return out;
}

}  // namespace laflector::detection
