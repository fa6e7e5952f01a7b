#pragma once
/// @file Optimal assignment for data association: gating (+inf) on top of
/// the project's one Hungarian solver (assignment/hungarian.h).

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace laflector::tracking {

/// Cost of a forbidden pair (outside the gate). Any cost >= kInfeasible is
/// never assigned.
constexpr double kInfeasible = std::numeric_limits<double>::infinity();

/// Minimum-cost assignment of rows to columns of a rectangular cost matrix
/// (any shape). Returns for each row the column it is assigned to, or -1.
/// With rows <= cols every row gets a column unless all its feasible columns
/// are taken; with rows > cols every column gets a row. The solution
/// maximises the number of feasible pairs first, then minimises their total
/// cost. Infeasible entries are +inf (or any value >= kInfeasible).
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost);

/// Total cost of an assignment (ignoring -1 rows).
double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_col);

}  // namespace laflector::tracking
