#include "tracking/hungarian.h"

#include <algorithm>
#include <cmath>

#include "assignment/hungarian.h"

namespace laflector::tracking {

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  if (n == 0) return {};
  if (m == 0) return std::vector<int>(n, -1);
  // Infeasible pairs become one large finite cost, larger than any sum of
  // feasible costs, so the optimum first maximises the feasible pairs; they
  // are then removed from the answer.
  double max_feasible = 0.0;
  bool any_feasible = false;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      if (cost(i, j) < kInfeasible && std::isfinite(cost(i, j))) {
        max_feasible = std::max(max_feasible, std::abs(cost(i, j)));
        any_feasible = true;
      }
  if (!any_feasible) return std::vector<int>(n, -1);
  const double big = (max_feasible + 1.0) * (std::min(n, m) + 1) * 2.0;
  std::vector<double> a(static_cast<std::size_t>(n) * m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      a[static_cast<std::size_t>(i) * m + j] =
          (cost(i, j) < kInfeasible && std::isfinite(cost(i, j))) ? cost(i, j) : big;
  std::vector<int> row_to_col = assignment::solveFinite(a, n, m);
  for (int i = 0; i < n; ++i) {
    const int j = row_to_col[i];
    if (j >= 0 && !(cost(i, j) < kInfeasible && std::isfinite(cost(i, j)))) row_to_col[i] = -1;
  }
  return row_to_col;
}

double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_col) {
  double total = 0.0;
  for (std::size_t i = 0; i < row_to_col.size(); ++i)
    if (row_to_col[i] >= 0) total += cost(static_cast<int>(i), row_to_col[i]);
  return total;
}

}  // namespace laflector::tracking
