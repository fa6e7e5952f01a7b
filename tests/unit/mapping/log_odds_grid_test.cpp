// The evidence grid's own log-odds storage (mapping/log_odds_grid.h) against
// MRPT's COccupancyGridMap2D, which it replaces so that the apps do not load
// libmrpt-maps: same extent and cell count from the same constructor
// arguments, same cells after the same updates, same probabilities.
#include <gtest/gtest.h>

#include <mrpt/maps/COccupancyGridMap2D.h>

#include <cstring>
#include <random>

#include "mapping/log_odds_grid.h"

namespace laflector::mapping {
namespace {

using Mrpt = mrpt::maps::COccupancyGridMap2D;

TEST(LogOddsGrid, ExtentMatchesMrptForManyBounds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-60.0f, 60.0f);
  const float resolutions[] = {0.05f, 0.1f, 0.025f, 0.2f, 0.07f};
  for (int i = 0; i < 2000; ++i) {
    const float res = resolutions[i % 5];
    float a = coord(rng), b = coord(rng), c = coord(rng), d = coord(rng);
    if (i % 3 == 0) {  // bounds on multiples of 4 m, as the evidence grid grows
      a = std::floor(a / 4.0f) * 4.0f;
      b = a + 4.0f * (1 + i % 7);
      c = std::floor(c / 4.0f) * 4.0f;
      d = c + 4.0f * (1 + i % 5);
      a = static_cast<float>(std::floor(a / res) * res);
      b = static_cast<float>(std::ceil(b / res) * res);
    }
    if (b - a < 1.0f) b = a + 1.0f + static_cast<float>(i % 3);
    if (d - c < 1.0f) d = c + 1.0f + static_cast<float>(i % 2);
    const Mrpt m(a, b, c, d, res);
    const LogOddsGrid g(a, b, c, d, res);
    ASSERT_EQ(g.getSizeX(), m.getSizeX()) << a << " " << b << " " << res;
    ASSERT_EQ(g.getSizeY(), m.getSizeY()) << c << " " << d << " " << res;
    ASSERT_EQ(g.getXMin(), m.getXMin());
    ASSERT_EQ(g.getYMin(), m.getYMin());
    ASSERT_EQ(g.getResolution(), m.getResolution());
    ASSERT_EQ(g.getRawMap(), m.getRawMap());
  }
}

TEST(LogOddsGrid, UpdatesAndProbabilitiesMatchMrpt) {
  Mrpt m(-12.0f, 16.0f, -8.0f, 4.0f, 0.05f);
  LogOddsGrid g(-12.0f, 16.0f, -8.0f, 4.0f, 0.05f);
  for (float p : {0.7f, 0.55f, 0.9f, 0.999f}) {
    ASSERT_EQ(LogOddsGrid::p2l(p), Mrpt::p2l(p));
    ASSERT_EQ(LogOddsGrid::p2l(1.0f - p), Mrpt::p2l(1.0f - p));
  }
  for (int l = LogOddsGrid::OCCGRID_CELLTYPE_MIN; l <= LogOddsGrid::OCCGRID_CELLTYPE_MAX; ++l)
    ASSERT_EQ(LogOddsGrid::l2p(static_cast<int8_t>(l)), Mrpt::l2p(static_cast<int8_t>(l)));
  const int8_t l_occ = Mrpt::p2l(0.7f), l_free = Mrpt::p2l(1.0f - 0.45f);
  const int8_t thr_occ = static_cast<int8_t>(Mrpt::OCCGRID_CELLTYPE_MIN + l_occ);
  const int8_t thr_free = static_cast<int8_t>(Mrpt::OCCGRID_CELLTYPE_MAX - l_free);
  std::mt19937 rng(3);
  std::uniform_int_distribution<unsigned> x(0, m.getSizeX() - 1), y(0, m.getSizeY() - 1), coin(0, 2);
  for (int i = 0; i < 200000; ++i) {
    const unsigned cx = x(rng) % 40, cy = y(rng) % 30;  // a corner, so that cells saturate
    if (coin(rng) == 0) {
      Mrpt::updateCell_fast_occupied(cx, cy, l_occ, thr_occ, m.getRow(0), m.getSizeX());
      LogOddsGrid::updateCell_fast_occupied(cx, cy, l_occ, thr_occ, g.getRow(0), g.getSizeX());
    } else {
      Mrpt::updateCell_fast_free(cx, cy, l_free, thr_free, m.getRow(0), m.getSizeX());
      LogOddsGrid::updateCell_fast_free(cx, cy, l_free, thr_free, g.getRow(0), g.getSizeX());
    }
  }
  ASSERT_EQ(g.getRawMap(), m.getRawMap());
  int saturated = 0;
  for (int8_t c : g.getRawMap()) saturated += c == LogOddsGrid::OCCGRID_CELLTYPE_MIN || c == LogOddsGrid::OCCGRID_CELLTYPE_MAX;
  EXPECT_GT(saturated, 100);
  for (int cy = -2; cy < static_cast<int>(m.getSizeY()) + 2; cy += 7)
    for (int cx = -2; cx < static_cast<int>(m.getSizeX()) + 2; cx += 5) ASSERT_EQ(g.getCell(cx, cy), m.getCell(cx, cy));
}

}  // namespace
}  // namespace laflector::mapping
