#pragma once
/// @file Pairing legs into people, shared by the heuristic and the network
/// detector: greedy, closest pair first, each leg in at most one pair.

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace laflector::detection {

/// Index pairs (a < b) of centres closer than max_m, closest first, each
/// index used once; `used` (resized to centres.size()) marks paired ones.
std::vector<std::pair<std::size_t, std::size_t>> pairClosest(const std::vector<Eigen::Vector2d>& centres, double max_m,
                                                             std::vector<bool>& used);

}  // namespace laflector::detection
