#pragma once
/// @file What every detector hands to the tracker: person candidates of one
/// scan of one sensor, in that sensor's frame.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace laflector::detection {

struct Detection {
  Eigen::Vector2d position_m{0, 0};                      ///< centroid, sensor frame [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.01;  ///< sensor frame [m^2]
  double width_m = 0.0;      ///< extent first to last point [m]
  int npoints = 0;           ///< beams in the cluster(s)
  double likelihood = 1.0;   ///< person likelihood in [0, 1]
  /// Most of its returns lie in front of the empty-site reference
  /// (DetectionPipeline::setReference): a person-shaped thing that was not
  /// there when the site was empty, so a person however long it stays
  /// (the tracker asks no travel of it). Not sent over LCM.
  bool off_reference = false;
};

struct SensorDetections {
  std::string sensor;      ///< sensor name
  int64_t stamp_ns = 0;    ///< stamp of the scan [ns]
  int64_t seq = 0;         ///< scan sequence number
  std::vector<Detection> detections;
};

}  // namespace laflector::detection
