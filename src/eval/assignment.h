#pragma once
/// @file Rectangular linear assignment for the metrics: forbidden pairs
/// (inf/NaN) on top of the project's one Hungarian solver
/// (assignment/hungarian.h).

#include <utility>
#include <vector>

namespace laflector::eval {

/// Row-major cost matrix.
struct CostMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> cost;  ///< rows * cols; +inf or NaN marks a forbidden pair
  CostMatrix(int r, int c, double fill) : rows(r), cols(c), cost(static_cast<std::size_t>(r) * c, fill) {}
  double& at(int r, int c) { return cost[static_cast<std::size_t>(r) * cols + c]; }
  double at(int r, int c) const { return cost[static_cast<std::size_t>(r) * cols + c]; }
};

/// Min-cost assignment over all finite costs: pairs (row, col), each row and
/// column at most once. Forbidden pairs (inf/NaN) are never returned. Like
/// py-motmetrics (and scipy with expensive edges), the result has the maximum
/// number of allowed pairs first and the least total cost among those.
/// Ties are broken deterministically (lowest indices first).
std::vector<std::pair<int, int>> solveAssignment(const CostMatrix& m);

}  // namespace laflector::eval
