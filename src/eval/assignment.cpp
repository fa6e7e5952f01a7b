#include "eval/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "assignment/hungarian.h"

namespace laflector::eval {
std::vector<std::pair<int, int>> solveAssignment(const CostMatrix& m) {
  std::vector<std::pair<int, int>> out;
  if (m.rows == 0 || m.cols == 0) return out;
  // Forbidden pairs get a cost l so large that taking one of them never beats
  // a solution with one more allowed pair: l = 2 r c + 1 (as py-motmetrics).
  double c = 0.0;
  bool any = false;
  for (double x : m.cost)
    if (std::isfinite(x)) {
      c = std::max(c, std::abs(x));
      any = true;
    }
  if (!any) return out;
  c += 1.0;
  const int r = std::min(m.rows, m.cols);
  const double forbidden = 2.0 * r * c + 1.0;
  std::vector<double> a(m.cost.size());
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::isfinite(m.cost[k]) ? m.cost[k] : forbidden;
  const std::vector<int> col = assignment::solveFinite(a, m.rows, m.cols);
  for (int i = 0; i < m.rows; ++i)
    if (col[i] >= 0 && std::isfinite(m.at(i, col[i]))) out.emplace_back(i, col[i]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace laflector::eval
