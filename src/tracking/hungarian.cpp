#include "tracking/hungarian.h"


#include "assignment/hungarian.h"

namespace laflector::tracking {

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  // Row-major copy: +inf (kInfeasible) and any non-finite cost is outside the gate.
  std::vector<double> a(static_cast<std::size_t>(n) * m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) a[static_cast<std::size_t>(i) * m + j] = cost(i, j);
  return assignment::solve(a, n, m);
}

double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_col) {
  double total = 0.0;
  for (std::size_t i = 0; i < row_to_col.size(); ++i)
    if (row_to_col[i] >= 0) total += cost(static_cast<int>(i), row_to_col[i]);
  return total;
}

}  // namespace laflector::tracking
