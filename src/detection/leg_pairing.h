#pragma once
/// @file People from leg clusters, shared by the heuristic, the trees and the
/// network detector: greedy pairing (closest pair first, each leg in at most
/// one pair) and the detection a pair of leg clusters, or one cluster, makes.

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "detection/clustering.h"
#include "detection/detection.h"

namespace laflector::detection {

/// Index pairs (a < b) of centres closer than max_m, closest first, each
/// index used once; `used` (resized to centres.size()) marks paired ones.
std::vector<std::pair<std::size_t, std::size_t>> pairClosest(const std::vector<Eigen::Vector2d>& centres, double max_m,
                                                             std::vector<bool>& used);

/// p moved offset_m further along its ray from the sensor (the origin), since
/// a scan sees the near surface of a leg or torso, not its centre; p itself
/// when it is at the origin.
Eigen::Vector2d movedAlongRay(const Eigen::Vector2d& p, double offset_m);

/// One cluster as a person: at its centroid moved center_offset_m along the
/// ray, with its covariance, width and point count, likelihood clamped to [0, 1].
Detection clusterDetection(const Cluster& c, double likelihood, double center_offset_m);

/// Two leg clusters a, b (centres centre_a, centre_b) as one person: at the
/// midpoint, covariance the mean of the two estimates plus the spread between
/// them (the centre is known to about half the leg distance), width the outer
/// extent of both, both point counts; likelihood clamped to [0, 1].
Detection legPairDetection(const Cluster& a, const Cluster& b, const Eigen::Vector2d& centre_a,
                           const Eigen::Vector2d& centre_b, double likelihood);

}  // namespace laflector::detection
