#pragma once
/// @file Geometric features of one cluster, as the ROS leg_detector computes
/// them for its random-trees classifier (Arras et al. 2007, "Using boosted
/// features for the detection of people in 2D range data"), plus the point
/// count test of LaFlector's heuristic. Every feature is a float so a row can
/// go straight into an OpenCV ml sample matrix.
///
/// Neighbour features look at the scan itself, not only at the clusters: the
/// previous/next beam outside the cluster (skipping up to two no-returns) is
/// its neighbour. So a cluster has the same features with or without a
/// background model, and one trained model serves both modes.

#include <array>
#include <string>
#include <vector>

#include "detection/clustering.h"
#include "sensors/scan.h"

namespace laflector::detection {

/// Feature order (index = position in ClusterFeatures).
enum ClusterFeature : int {
  kFeatNumPoints = 0,     ///< points in the cluster
  kFeatWidth,             ///< first to last point [m]
  kFeatLength,            ///< extent along the principal axis [m]
  kFeatDepth,             ///< extent across it [m]
  kFeatStdDev,            ///< sqrt(mean |p - centroid|^2) [m]
  kFeatMeanMedianDev,     ///< mean |p - median point| (per-axis median) [m]
  kFeatJumpPrev,          ///< distance first point -> previous neighbour (capped) [m]
  kFeatJumpNext,          ///< distance last point -> next neighbour (capped) [m]
  kFeatRangeStepPrev,     ///< range of the previous neighbour - range of the first point (signed, capped) [m]
  kFeatRangeStepNext,     ///< same on the other side [m]
  kFeatLinearity,         ///< mean squared residual to the total-least-squares line [m^2]
  kFeatCircularity,       ///< mean squared residual to the fitted circle [m^2]
  kFeatRadius,            ///< radius of the fitted circle (capped) [m]
  kFeatBoundaryLength,    ///< sum of the distances between consecutive points [m]
  kFeatBoundaryRegularity,///< std of those distances [m]
  kFeatMeanCurvature,     ///< mean curvature of consecutive triples, 4 A / (|ab| |bc| |ca|) [1/m]
  kFeatMeanAngleDiff,     ///< mean |turning angle| between consecutive segments [rad]
  kFeatIavMean,           ///< inscribed angle (first, p, last) mean [rad]
  kFeatIavStd,            ///< inscribed angle std [rad]
  kFeatRange,             ///< distance of the centroid from the sensor [m]
  kFeatCountRatio,        ///< n / n_expected of a solid object of that width at that range
  kClusterFeatureCount
};

using ClusterFeatures = std::array<float, kClusterFeatureCount>;

/// Names of the features, in order (for CSV headers and docs).
const std::vector<std::string>& clusterFeatureNames();

/// Jump and range-step value when a side has no neighbour return [m].
constexpr float kFeatureNoNeighbourM = 5.0f;

/// Features of one cluster of `scan`.
ClusterFeatures computeClusterFeatures(const Cluster& cluster, const sensors::Scan& scan);
/// Features of every cluster, same order.
std::vector<ClusterFeatures> computeClusterFeatures(const std::vector<Cluster>& clusters, const sensors::Scan& scan);

}  // namespace laflector::detection
