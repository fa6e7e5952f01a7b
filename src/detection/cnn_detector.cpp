#include "detection/cnn_detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "detection/leg_pairing.h"

namespace laflector::detection {

void CnnOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (!(threshold > 0 && threshold < 1)) fail("threshold must be in (0, 1)");
  if (min_blob_px < 1) fail("min_blob_px must be >= 1");
  if (!(leg_pair_max_m > 0)) fail("leg_pair_max_m must be > 0");
  if (!(single_leg_factor >= 0 && single_leg_factor <= 1)) fail("single_leg_factor must be in [0, 1]");
  if (threads < 0 || threads > 64) fail("threads must be in [0, 64]");
  if (!(std::abs(center_offset_m) <= 0.5)) fail("center_offset_m must be in [-0.5, 0.5] m");
  image.validate(where + ": image");
}

struct CnnDetector::Net {
  cv::dnn::Net net;
};

CnnDetector::CnnDetector(CnnOptions options, LearnedDetectorOptions learned)
    : options_(std::move(options)), learned_(std::move(learned)), net_(std::make_unique<Net>()) {
  options_.validate("CnnOptions");
  learned_.validate("cnn detector");
  model_path_ = learned_.model.empty() ? defaultModelPath("cnn") : learned_.model;
  const std::string what = "cnn detector model '" + model_path_ + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(model_path_, ec)) throw ConfigError(what + ": no such file");
  try {
    net_->net = cv::dnn::readNetFromONNX(model_path_);
  } catch (const cv::Exception& e) {
    throw ConfigError(what + ": not an ONNX model OpenCV can read (" + std::string(e.err) + ")");
  }
  if (net_->net.empty()) throw ConfigError(what + ": the ONNX file holds no network");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  if (options_.threads > 0) cv::setNumThreads(options_.threads);
  // One small forward pass now, so that a model of the wrong shape fails here
  // and not at the first scan.
  cv::Mat probe;
  try {
    probe = probability(cv::Mat::zeros(32, 32, CV_8U));
  } catch (const cv::Exception& e) {
    throw ConfigError(what + ": cannot run on a 1x1x32x32 occupancy image (" + std::string(e.err) + ")");
  }
}

CnnDetector::~CnnDetector() = default;

cv::Mat CnnDetector::probability(const cv::Mat& occupancy) const {
  cv::Mat f;
  occupancy.convertTo(f, CV_32F);
  const int dims[4] = {1, 1, f.rows, f.cols};
  cv::Mat blob(4, dims, CV_32F, f.data);
  net_->net.setInput(blob);
  cv::Mat out = net_->net.forward();
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != 1 || out.size[2] != f.rows || out.size[3] != f.cols) {
    CV_Error(cv::Error::StsUnmatchedSizes, "network output is not 1x1xHxW of its input");
  }
  return cv::Mat(f.rows, f.cols, CV_32F, out.ptr<float>()).clone();
}

std::vector<LegBlob> CnnDetector::blobs(const cv::Mat& prob, const cv::Mat& occupancy, const ImageGeometry& g) const {
  cv::Mat mask = prob > options_.threshold;  // CV_8U 0/255
  cv::Mat labels;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  struct Acc {
    double w = 0, wr = 0, wc = 0, max = 0;
    int area = 0, occupied = 0;
  };
  std::vector<Acc> acc(static_cast<std::size_t>(std::max(n, 1)));
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const float* p = prob.ptr<float>(r);
    const uint8_t* o = occupancy.ptr<uint8_t>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (l[c] == 0) continue;
      Acc& a = acc[static_cast<std::size_t>(l[c])];
      a.w += p[c], a.wr += p[c] * r, a.wc += p[c] * c;
      a.max = std::max(a.max, static_cast<double>(p[c]));
      ++a.area;
      a.occupied += o[c] != 0;
    }
  }
  std::vector<LegBlob> out;
  for (int k = 1; k < n; ++k) {
    const Acc& a = acc[static_cast<std::size_t>(k)];
    if (a.area < options_.min_blob_px || a.w <= 0) continue;
    LegBlob b;
    b.centre_m = g.toPoint(a.wr / a.w, a.wc / a.w);
    b.score = a.max;
    b.area_px = a.area;
    b.occupied_px = a.occupied;
    out.push_back(b);
  }
  return out;
}

std::vector<Detection> CnnDetector::people(const std::vector<LegBlob>& legs) const {
  std::vector<Detection> out;
  std::vector<Eigen::Vector2d> centres;
  for (const LegBlob& b : legs) centres.push_back(b.centre_m);
  std::vector<bool> used;
  const double res = options_.image.resolution_m;
  const double sigma2 = 0.03 * 0.03;  // a blob centre is known to about a leg radius / 2
  for (const auto& [a, b] : pairClosest(centres, options_.leg_pair_max_m, used)) {
    Detection d;
    d.position_m = 0.5 * (centres[a] + centres[b]);
    const Eigen::Vector2d half = 0.5 * (centres[a] - centres[b]);
    // As the heuristic: the mean of two estimates plus the spread between them.
    d.covariance = Eigen::Matrix2d::Identity() * 0.5 * sigma2 + half * half.transpose();
    d.width_m = (centres[a] - centres[b]).norm() + res * std::sqrt(0.5 * (legs[a].area_px + legs[b].area_px));
    d.npoints = legs[a].occupied_px + legs[b].occupied_px;
    d.likelihood = std::clamp(0.5 * (legs[a].score + legs[b].score), 0.0, 1.0);
    if (d.likelihood >= learned_.min_score) out.push_back(d);
  }
  for (std::size_t k = 0; k < legs.size(); ++k) {
    if (used[k]) continue;
    Detection d;
    d.position_m = centres[k];
    // One blob: the person's centre is within a leg spacing of it.
    d.covariance = Eigen::Matrix2d::Identity() * (sigma2 + 0.15 * 0.15);
    d.width_m = res * std::sqrt(static_cast<double>(legs[k].area_px));
    d.npoints = legs[k].occupied_px;
    d.likelihood = std::clamp(legs[k].score * options_.single_leg_factor, 0.0, 1.0);
    if (d.likelihood >= learned_.min_score) out.push_back(d);
  }
  for (Detection& d : out) d.position_m = movedAlongRay(d.position_m, options_.center_offset_m);
  return out;
}

cv::Mat cnnInputImage(const std::vector<Cluster>& clusters, const DetectorContext& ctx, const CnnOptions& options,
                      ImageGeometry& geometry) {
  std::vector<Eigen::Vector2d> points;
  if (ctx.scan && (options.draw_whole_scan || !ctx.kept_beams)) {
    points = sensors::returnPoints(*ctx.scan);
  } else if (ctx.scan) {
    const auto& kept = *ctx.kept_beams;
    for (std::size_t i = 0; i < ctx.scan->size() && i < kept.size(); ++i) {
      if (kept[i] && ctx.scan->isReturn(i)) points.push_back(ctx.scan->point(i));
    }
  } else {
    for (const Cluster& c : clusters) points.insert(points.end(), c.points.begin(), c.points.end());
  }
  OccupancyImageOptions io = options.image;
  if (!ctx.scan && io.window == ImageWindow::kAuto) io.window = ImageWindow::kCentred;
  geometry = imageGeometry(ctx.scan ? *ctx.scan : sensors::Scan{}, io);
  return renderOccupancy(points, geometry);
}

std::vector<Detection> CnnDetector::detect(const std::vector<Cluster>& clusters, const DetectorContext& ctx) {
  ImageGeometry geometry;
  const cv::Mat image = cnnInputImage(clusters, ctx, options_, geometry);
  if (cv::countNonZero(image) == 0) return {};
  return people(blobs(probability(image), image, geometry));
}

}  // namespace laflector::detection
