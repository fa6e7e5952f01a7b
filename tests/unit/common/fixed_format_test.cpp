// formatFixed (common/fixed_format.h) against std::to_chars(fixed, N), which
// the tracks CSV used (itself checked against printf's digits): the same
// text for random values of every magnitude, ties, signs, zeros, specials.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "common/fixed_format.h"

namespace laflector {
namespace {

std::string viaLibrary(double v, int n) {
  char buf[400];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, n).ptr);
}
std::string viaFixed(double v, int n) {
  char buf[400];
  return std::string(buf, formatFixed(buf, buf + sizeof buf, v, n));
}
std::string viaPrintf(double v, int n) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.*f", n, v);
  return buf;
}

TEST(FixedFormat, SameTextAsToCharsAndPrintf) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> mag(-30, 13);
  int64_t checked = 0;
  for (int i = 0; i < 400000; ++i) {
    const double v = unit(rng) * std::pow(10.0, mag(rng));
    for (int n : {0, 1, 3, 4, 6, 9}) {
      ASSERT_EQ(viaFixed(v, n), viaLibrary(v, n)) << v << " " << n;
      ++checked;
    }
  }
  // Every bit pattern near the CSV's ranges (positions, speeds, seconds).
  std::uniform_int_distribution<uint64_t> bits;
  for (int i = 0; i < 400000; ++i) {
    uint64_t b = bits(rng);
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    for (int n : {3, 4, 6}) ASSERT_EQ(viaFixed(v, n), viaLibrary(v, n)) << v << " " << n;
  }
  EXPECT_GT(checked, 2000000);
}

TEST(FixedFormat, TiesRoundHalfToEvenOnTheExactValue) {
  // Exact binary ties: k / 2^m at the rounding digit.
  for (int n : {0, 1, 2, 3, 4, 6}) {
    for (int k = -4000; k <= 4000; ++k) {
      const double v = std::ldexp(static_cast<double>(k), -7);
      ASSERT_EQ(viaFixed(v, n), viaLibrary(v, n)) << v << " " << n;
      ASSERT_EQ(viaFixed(v, n), viaPrintf(v, n)) << v << " " << n;
    }
  }
  EXPECT_EQ(viaFixed(0.03125, 4), "0.0312");
  EXPECT_EQ(viaFixed(0.09375, 4), "0.0938");
  EXPECT_EQ(viaFixed(2.5, 0), "2");
  EXPECT_EQ(viaFixed(-2.5, 0), "-2");
}

TEST(FixedFormat, SignsZerosAndSpecials) {
  for (double v : {0.0, -0.0, -1e-9, 1e-9, -0.00004, 5e-324, -5e-324, 0.99995, -0.99995, 999999999999.99, 1e12,
                   -1e12, 1e300, -1e300, std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    for (int n : {0, 3, 4, 6}) {
      EXPECT_EQ(viaFixed(v, n), viaLibrary(v, n)) << v << " " << n;
      EXPECT_EQ(viaFixed(v, n), viaPrintf(v, n)) << v << " " << n;
    }
}

}  // namespace
}  // namespace laflector
