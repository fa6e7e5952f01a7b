#pragma once
/// @file (internal to mapping/evidence_grid.cpp and its test)

#include <cmath>
#include <cstdint>
#include <vector>

// Header-only: MRPT's log-odds tables, without its library.
#include <mrpt/maps/CLogOddsGridMapLUT.h>

#include "mrpt_module/api.h"

namespace laflector::mapping {

/// The storage and arithmetic of MRPT's COccupancyGridMap2D (8-bit log-odds
/// cells, as Debian's MRPT is built), without linking libmrpt-maps (whose
/// dependencies cost every app ~0.2 s of start-up): MRPT's own lookup
/// tables (header-only), its setSize() rounding (mrpt::round, i.e. lrint),
/// its update rules. The cells are bit for bit those an MRPT grid holds
/// (tests/unit/mapping/log_odds_grid_test.cpp); the file is
/// written by MRPT itself (mrpt_module).
class LogOddsGrid {
 public:
  using cellType = int8_t;
  using Traits = mrpt::maps::detail::logoddscell_traits<cellType>;
  static constexpr cellType OCCGRID_CELLTYPE_MIN = Traits::CELLTYPE_MIN;
  static constexpr cellType OCCGRID_CELLTYPE_MAX = Traits::CELLTYPE_MAX;

  LogOddsGrid() = default;  // empty until the first insertion covers an extent
  LogOddsGrid(float x_min, float x_max, float y_min, float y_max, float res) : spec_{x_min, x_max, y_min, y_max, res} {
    const auto round = [](float v) { return static_cast<int>(std::lrint(static_cast<double>(v))); };
    x_min_ = res * round(x_min / res);
    y_min_ = res * round(y_min / res);
    x_max_ = res * round(x_max / res);
    y_max_ = res * round(y_max / res);
    res_ = res;
    size_x_ = static_cast<unsigned>(round((x_max_ - x_min_) / res_));
    size_y_ = static_cast<unsigned>(round((y_max_ - y_min_) / res_));
    map_.assign(static_cast<std::size_t>(size_x_) * size_y_, p2l(0.5f));
  }
  unsigned getSizeX() const { return size_x_; }
  unsigned getSizeY() const { return size_y_; }
  float getXMin() const { return x_min_; }
  float getYMin() const { return y_min_; }
  float getResolution() const { return res_; }
  const std::vector<cellType>& getRawMap() const { return map_; }
  cellType* getRow(int cy) { return &map_[static_cast<std::size_t>(cy) * size_x_]; }
  float getCell(int x, int y) const {
    if (static_cast<unsigned>(x) >= size_x_ || static_cast<unsigned>(y) >= size_y_) return 0.5f;
    return l2p(map_[static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * size_x_]);
  }
  const mrpt_module::GridmapSpec& spec() const { return spec_; }

  static float l2p(cellType l) { return lut().l2p(l); }
  static cellType p2l(float p) { return lut().p2l(p); }
  static void updateCell_fast_occupied(unsigned x, unsigned y, cellType logodd_obs, cellType thres, cellType* map,
                                       unsigned size_x) {
    cellType* c = map + (x + y * size_x);
    if (*c > thres) *c = static_cast<cellType>(*c - logodd_obs);
    else *c = OCCGRID_CELLTYPE_MIN;
  }
  static void updateCell_fast_free(unsigned x, unsigned y, cellType logodd_obs, cellType thres, cellType* map,
                                   unsigned size_x) {
    cellType* c = map + (x + y * size_x);
    if (*c < thres) *c = static_cast<cellType>(*c + logodd_obs);
    else *c = OCCGRID_CELLTYPE_MAX;
  }

 private:
  static mrpt::maps::CLogOddsGridMapLUT<cellType>& lut() {
    static mrpt::maps::CLogOddsGridMapLUT<cellType> table;
    return table;
  }
  mrpt_module::GridmapSpec spec_;
  float x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0, res_ = 0.05f;
  unsigned size_x_ = 0, size_y_ = 0;
  std::vector<cellType> map_;
};

}  // namespace laflector::mapping
