#include "assignment/hungarian.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <cmath>

namespace laflector::assignment {

namespace {

// n rows <= m columns, a row-major n x m, all finite. Potentials u (rows) and
// v (columns); p[j] is the row matched to column j (1-based, 0 = the virtual
// start), way[j] the previous column on the augmenting path. Each of the n
// phases is O(n m).
std::vector<int> solveWide(const std::vector<double>& a, int n, int m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  std::vector<double> minv(m + 1);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      const double* row = a.data() + static_cast<std::size_t>(i0 - 1) * m;
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = row[j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> solveFinite(const std::vector<double>& cost, int rows, int cols) {
  if (rows < 0 || cols < 0 || cost.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
    throw std::invalid_argument("assignment::solveFinite: cost size is not rows x cols");
  if (rows == 0) return {};
  if (cols == 0) return std::vector<int>(rows, -1);
  if (rows <= cols) return solveWide(cost, rows, cols);
  std::vector<double> t(cost.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) t[static_cast<std::size_t>(j) * rows + i] = cost[static_cast<std::size_t>(i) * cols + j];
  const std::vector<int> col_to_row = solveWide(t, cols, rows);
  std::vector<int> row_to_col(rows, -1);
  for (int j = 0; j < cols; ++j)
    if (col_to_row[j] >= 0) row_to_col[col_to_row[j]] = j;
  return row_to_col;
}

std::vector<int> solve(const std::vector<double>& cost, int rows, int cols) {
  if (rows <= 0) return {};
  std::vector<int> col(static_cast<std::size_t>(rows), -1);
  if (cols <= 0) return col;
  double c = 0.0;
  bool any = false;
  for (double x : cost)
    if (std::isfinite(x)) {
      c = std::max(c, std::abs(x));
      any = true;
    }
  if (!any) return col;
  c += 1.0;
  const double forbidden = 2.0 * std::min(rows, cols) * c + 1.0;
  std::vector<double> a(cost.size());
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::isfinite(cost[k]) ? cost[k] : forbidden;
  col = solveFinite(a, rows, cols);
  for (int i = 0; i < rows; ++i) {
    const int j = col[static_cast<std::size_t>(i)];
    if (j >= 0 && !std::isfinite(cost[static_cast<std::size_t>(i) * cols + j])) col[static_cast<std::size_t>(i)] = -1;
  }
  return col;
}

}  // namespace laflector::assignment
