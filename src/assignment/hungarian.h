#pragma once
/// @file The linear assignment solver of the project (Hungarian /
/// Kuhn-Munkres with potentials, shortest augmenting path form, O(n^2 m)).
/// tracking::solveAssignment (association, Eigen costs, +inf = outside the
/// gate) and eval::solveAssignment (metrics, row-major costs, inf/NaN =
/// forbidden) only change the matrix's layout and call solve().

#include <vector>

namespace laflector::assignment {

/// Minimum-cost assignment of a rectangular matrix with finite costs only,
/// `cost` row-major rows x cols (any shape). Returns the column of each row,
/// or -1 (only when rows > cols: every column then gets exactly one row; with
/// rows <= cols every row gets a column). Deterministic: the same matrix gives
/// the same answer, ties included.
std::vector<int> solveFinite(const std::vector<double>& cost, int rows, int cols);

/// Minimum-cost assignment where a non-finite cost (+inf, -inf, NaN) forbids
/// the pair: the most allowed pairs first, then the least total cost among
/// them (as py-motmetrics, and scipy with expensive edges). Forbidden pairs
/// get the finite cost l = 2 r c + 1 (r = min(rows, cols), c = 1 + the largest
/// |allowed cost|), so taking one never beats one more allowed pair, and are
/// then dropped. Returns the column of each row, -1 for none. Deterministic,
/// ties included (what the metrics' cross-checks need).
std::vector<int> solve(const std::vector<double>& cost, int rows, int cols);

}  // namespace laflector::assignment
