// The shared Hungarian solver against brute force (every injective map) on
// random rectangular matrices, and its shapes and argument checks. The
// wrappers' own behaviour (gating, forbidden pairs) is tested in
// tests/unit/tracking/hungarian_test.cpp and tests/unit/eval/assignment_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "assignment/hungarian.h"

namespace laflector::assignment {
namespace {

double total(const std::vector<double>& c, int cols, const std::vector<int>& row_to_col) {
  double t = 0.0;
  for (std::size_t i = 0; i < row_to_col.size(); ++i)
    if (row_to_col[i] >= 0) t += c[i * static_cast<std::size_t>(cols) + static_cast<std::size_t>(row_to_col[i])];
  return t;
}

// Least cost over all assignments of min(rows, cols) pairs.
double bruteForce(const std::vector<double>& c, int rows, int cols) {
  const bool wide = rows <= cols;
  const int n = wide ? rows : cols, m = wide ? cols : rows;
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // the first n entries of each permutation of m: every injective map n -> m
    double t = 0.0;
    for (int i = 0; i < n; ++i)
      t += wide ? c[static_cast<std::size_t>(i) * cols + perm[i]] : c[static_cast<std::size_t>(perm[i]) * cols + i];
    best = std::min(best, t);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(AssignmentCore, KnownThreeByThree) {
  // The optimum is rows 0, 1, 2 -> columns 1, 0, 2: 1 + 2 + 2 = 5.
  const std::vector<double> c = {4, 1, 3,  //
                                 2, 0, 5,  //
                                 3, 2, 2};
  EXPECT_EQ(solveFinite(c, 3, 3), (std::vector<int>{1, 0, 2}));
}

TEST(AssignmentCore, OptimalOnRandomRectangularMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 20.0);
  for (int rows = 1; rows <= 6; ++rows)
    for (int cols = 1; cols <= 6; ++cols)
      for (int k = 0; k < 20; ++k) {
        std::vector<double> c(static_cast<std::size_t>(rows) * cols);
        for (double& x : c) x = std::round(u(rng));  // integers: plenty of ties
        const std::vector<int> a = solveFinite(c, rows, cols);
        ASSERT_EQ(static_cast<int>(a.size()), rows);
        std::set<int> used;
        int assigned = 0;
        for (int j : a) {
          if (j < 0) continue;
          ++assigned;
          EXPECT_LT(j, cols);
          EXPECT_TRUE(used.insert(j).second) << "column " << j << " twice";
        }
        EXPECT_EQ(assigned, std::min(rows, cols));
        EXPECT_DOUBLE_EQ(total(c, cols, a), bruteForce(c, rows, cols)) << rows << "x" << cols << " #" << k;
        EXPECT_EQ(solveFinite(c, rows, cols), a) << "deterministic";
      }
}

TEST(AssignmentCore, EmptyShapesAndBadSizes) {
  EXPECT_TRUE(solveFinite({}, 0, 3).empty());
  EXPECT_EQ(solveFinite({}, 2, 0), (std::vector<int>{-1, -1}));
  EXPECT_THROW(solveFinite({1.0, 2.0}, 2, 2), std::invalid_argument);
}

}  // namespace
}  // namespace laflector::assignment
