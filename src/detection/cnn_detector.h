#pragma once
/// @file The occupancy-image network detector after PeTra (Guerrero-Higueras
/// et al. 2019): the scan drawn as an occupancy image (occupancy_image.h), a
/// small fully convolutional U-Net (scripts/train_cnn.py, run from an ONNX
/// file with OpenCV's DNN module on the CPU) that gives each pixel a leg
/// probability, blobs above a threshold as legs (probability-weighted
/// centres), legs paired into people as the heuristic pairs them.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "detection/cnn_options.h"
#include "detection/occupancy_image.h"
#include "detection/person_detector.h"

namespace laflector::detection {

/// One blob of the probability map.
struct LegBlob {
  Eigen::Vector2d centre_m{0, 0};  ///< probability-weighted centre, sensor frame [m]
  double score = 0.0;              ///< highest probability in the blob
  int area_px = 0;                 ///< pixels above the threshold
  int occupied_px = 0;             ///< of those, pixels with a drawn point
};

/// The network's input for one scan: the points detect() draws (see
/// CnnOptions::draw_whole_scan) in the window the options choose. Training
/// data is made with this same function.
cv::Mat cnnInputImage(const std::vector<Cluster>& clusters, const DetectorContext& context, const CnnOptions& options,
                      ImageGeometry& geometry);

class CnnDetector : public PersonDetector {
 public:
  /// Loads learned.model (empty: defaultModelPath("cnn")); a missing file or
  /// one OpenCV cannot run as the network (wrong input or output shape) is a
  /// ConfigError naming the file. Detections below learned.min_score are
  /// dropped.
  explicit CnnDetector(CnnOptions options = {}, LearnedDetectorOptions learned = {});
  ~CnnDetector() override;
  std::string name() const override { return "cnn"; }
  std::vector<Detection> detect(const std::vector<Cluster>& clusters, const DetectorContext& context) override;

  /// The network on one image (CV_8U or CV_32F, 0/1, rows x cols multiples
  /// of 4): the leg probability per pixel, CV_32F of the same size.
  cv::Mat probability(const cv::Mat& occupancy) const;
  /// Blobs of a probability map above the threshold, at least min_blob_px.
  std::vector<LegBlob> blobs(const cv::Mat& probability, const cv::Mat& occupancy, const ImageGeometry& g) const;
  /// People from blobs: pairs closer than leg_pair_max_m at their midpoint,
  /// the rest alone (likelihood times single_leg_factor); below min_score dropped.
  std::vector<Detection> people(const std::vector<LegBlob>& blobs) const;

  const CnnOptions& options() const { return options_; }
  const std::string& modelPath() const { return model_path_; }

 private:
  struct Net;
  CnnOptions options_;
  LearnedDetectorOptions learned_;
  std::string model_path_;
  std::unique_ptr<Net> net_;
};

}  // namespace laflector::detection
