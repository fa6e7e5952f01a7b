#pragma once
/// @file Clustering of a scan's moving points along the scan: consecutive
/// beams stay in one cluster while the gap between their points is below a
/// split distance that grows with range, because the spacing between
/// neighbouring beams on a surface grows as r * |dtheta|.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sensors/scan.h"

namespace laflector::detection {

struct ClusterOptions {
  /// Split distance d(r) = split_base_m + split_beam_factor * r * |dtheta| *
  /// (1 + skipped beams) between consecutive points [m]; r is the mean range
  /// of the two points. The base is the jump that separates two objects at
  /// short range (two legs, two people shoulder to shoulder).
  double split_base_m = 0.10;
  double split_beam_factor = 3.0;
  /// Non-moving beams (no return, background) bridged inside a cluster.
  int max_gap_beams = 1;
  /// Clusters with fewer points are dropped (isolated mixed pixels, noise).
  /// 2, not more: a leg 7 m away from a 0.5 deg scanner is two beams wide.
  int min_points = 2;
  /// A cluster must also hold the beams a surface this wide covers at its
  /// range: floor(min_width_m / (r * |dtheta|)) points (r its mean range) [m].
  /// A leg 0.1 m wide 1 m from a 0.35 deg scanner returns ~16 beams, so a
  /// 3-point cluster there is no leg (sunlit outdoor speckle, dust); 7 m away
  /// the rule asks for no more than min_points. 0 = off (the default; a
  /// sensor on a moving platform turns it on: detection/moving_sensor.h).
  double min_width_m = 0.0;
  /// Floor of a cluster's position covariance, per axis [m].
  double sigma_floor_m = 0.03;

  void validate(const std::string& where) const;
};

struct Cluster {
  std::vector<int> beams;                ///< beam indices, scan order
  std::vector<Eigen::Vector2d> points;   ///< sensor frame [m]
  Eigen::Vector2d centroid{0, 0};        ///< mean of the points, sensor frame [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< [m^2], with floor
  double width_m = 0.0;   ///< first to last point [m]
  double extent_m = 0.0;  ///< largest spread along the principal axis [m]
  double depth_m = 0.0;   ///< spread across the principal axis [m]
  double range_m = 0.0;   ///< distance of the centroid from the sensor [m]
  int npoints() const { return static_cast<int>(points.size()); }
};

/// Split distance for two consecutive points at mean range `range_m` with
/// `skipped` beams between them.
double splitDistance(const ClusterOptions& o, double range_m, double angle_increment_rad, int skipped);

/// Clusters the beams whose `moving` flag is set (size scan.size()); beams
/// that are not returns are never used. Clusters smaller than min_points are
/// dropped.
std::vector<Cluster> clusterScan(const sensors::Scan& scan, const std::vector<uint8_t>& moving,
                                 const ClusterOptions& options);

/// clusterScan's work on the returns already picked: `beams` (increasing)
/// and their points in the sensor frame (as scan.point() gives them).
/// Writes `out`; clusters no longer needed go to `spare`, and new ones are
/// taken from it, so that a caller that keeps both allocates nothing once
/// they have grown.
void clusterPoints(const sensors::Scan& scan, const std::vector<int>& beams, const std::vector<Eigen::Vector2d>& points,
                   const ClusterOptions& options, std::vector<Cluster>& out, std::vector<Cluster>& spare);

/// Clusters of every valid return of one scan (no background): what a
/// DetectionPipeline with use_background false hands its detector.
std::vector<Cluster> clusterAllReturns(const sensors::Scan& scan, const ClusterOptions& options = {});

/// Fills centroid, covariance, width, extent, depth and range from points.
void computeClusterStats(Cluster& c, double sigma_floor_m);

}  // namespace laflector::detection
