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
  const bool transpose = m.rows > m.cols;
  const int n = transpose ? m.cols : m.rows;
  const int k = transpose ? m.rows : m.cols;
  std::vector<double> a(static_cast<std::size_t>(n) * k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double x = transpose ? m.at(j, i) : m.at(i, j);
      a[static_cast<std::size_t>(i) * k + j] = std::isfinite(x) ? x : forbidden;
    }
  const std::vector<int> col = assignment::solveFinite(a, n, k);  // n <= k: every row gets a column
  for (int i = 0; i < n; ++i) {
    const int j = col[i];
    if (j < 0) continue;
    const int row = transpose ? j : i;
    const int cc = transpose ? i : j;
    if (std::isfinite(m.at(row, cc))) out.emplace_back(row, cc);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace laflector::eval
