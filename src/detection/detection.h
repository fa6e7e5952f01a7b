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
  /// One of its clusters (its only one, or one of its two legs) ends where
  /// another moving cluster, not its own, begins right beside it in the scan
  /// and nearer to the sensor (between them at most
  /// DetectorOptions::attached_gap_beams beams without a return, no beam seen
  /// through to the background): no free space separates the two, so it was
  /// not seen whole: part of one outline with that cluster (a bag, a trolley,
  /// the far side of a walker's outline) or someone half hidden behind it.
  /// attached_to_m: the nearer cluster's centroid, sensor frame [m]. Set by
  /// DetectionPipeline for detections made the way clusterDetection and
  /// legPairDetection make them (heuristic, trees); not sent over LCM.
  bool attached = false;
  Eigen::Vector2d attached_to_m{0, 0};
};

struct SensorDetections {
  std::string sensor;      ///< sensor name
  int64_t stamp_ns = 0;    ///< stamp of the scan [ns]
  int64_t seq = 0;         ///< scan sequence number
  std::vector<Detection> detections;
};

}  // namespace laflector::detection
