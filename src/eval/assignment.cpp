#include "eval/assignment.h"

#include "assignment/hungarian.h"

namespace laflector::eval {
std::vector<std::pair<int, int>> solveAssignment(const CostMatrix& m) {
  std::vector<std::pair<int, int>> out;
  if (m.rows == 0 || m.cols == 0) return out;
  const std::vector<int> col = assignment::solve(m.cost, m.rows, m.cols);
  for (int i = 0; i < m.rows; ++i)
    if (col[static_cast<std::size_t>(i)] >= 0) out.emplace_back(i, col[static_cast<std::size_t>(i)]);
  return out;  // by row: sorted
}

}  // namespace laflector::eval
