#pragma once
/// @file The linear assignment solver of the project (Hungarian /
/// Kuhn-Munkres with potentials, shortest augmenting path form, O(n^2 m)).
/// tracking::solveAssignment (association, Eigen costs, +inf = outside the
/// gate) and eval::solveAssignment (metrics, row-major costs, inf/NaN =
/// forbidden) are thin wrappers that turn forbidden pairs into a large finite
/// cost, call this, and drop those pairs again.

#include <vector>

namespace laflector::assignment {

/// Minimum-cost assignment of a rectangular matrix with finite costs only,
/// `cost` row-major rows x cols (any shape). Returns the column of each row,
/// or -1 (only when rows > cols: every column then gets exactly one row; with
/// rows <= cols every row gets a column). Deterministic: the same matrix gives
/// the same answer, ties included.
std::vector<int> solveFinite(const std::vector<double>& cost, int rows, int cols);

}  // namespace laflector::assignment
