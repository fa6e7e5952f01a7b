#include "mapping/evidence_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <vector>

#include "common/error.h"
#include "common/strict_yaml.h"
#include "mapping/grid_ray.h"
#include "mapping/log_odds_grid.h"
#include "mrpt_module/client.h"

namespace laflector::mapping {

using Grid = LogOddsGrid;
using Cell = Grid::cellType;

EvidenceGridOptions EvidenceGridOptions::fromMap(StrictMap& m) {
  EvidenceGridOptions o;
  o.enabled = m.get<bool>("enabled", o.enabled);
  o.resolution_m = m.get<double>("resolution_m", o.resolution_m);
  o.beam_step = m.get<int>("beam_step", o.beam_step);
  o.update_period_s = m.get<double>("update_period_s", o.update_period_s);
  o.max_ray_m = m.get<double>("max_ray_m", o.max_ray_m);
  o.p_hit = m.get<double>("p_hit", o.p_hit);
  o.p_pass = m.get<double>("p_pass", o.p_pass);
  o.free_margin_m = m.get<double>("free_margin_m", o.free_margin_m);
  o.no_return_margin_m = m.get<double>("no_return_margin_m", o.no_return_margin_m);
  o.no_return_min_seen_s = m.get<double>("no_return_min_seen_s", o.no_return_min_seen_s);
  o.static_occupied_p = m.get<double>("static_occupied_p", o.static_occupied_p);
  o.static_min_hits = m.get<int>("static_min_hits", o.static_min_hits);
  o.static_max_free_fraction = m.get<double>("static_max_free_fraction", o.static_max_free_fraction);
  o.static_radius_m = m.get<double>("static_radius_m", o.static_radius_m);
  o.seen_free_min = m.get<int>("seen_free_min", o.seen_free_min);
  o.observed_min = m.get<int>("observed_min", o.observed_min);
  o.observed_radius_m = m.get<double>("observed_radius_m", o.observed_radius_m);
  m.finish();
  o.validate(m.where());
  return o;
}

void EvidenceGridOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": evidence: " + what); };
  if (!(resolution_m >= 0.01 && resolution_m <= 1.0)) fail("resolution_m must be in [0.01, 1]");
  if (beam_step < 1) fail("beam_step must be >= 1");
  if (!(update_period_s >= 0.0 && update_period_s <= 60.0)) fail("update_period_s must be in [0, 60]");
  if (!(max_ray_m > 0.0 && max_ray_m <= 200.0)) fail("max_ray_m must be in (0, 200]");
  if (!(p_hit > 0.5 && p_hit < 1.0)) fail("p_hit must be in (0.5, 1)");
  if (!(p_pass > 0.0 && p_pass < 0.5)) fail("p_pass must be in (0, 0.5)");
  if (!(free_margin_m >= 0.0 && free_margin_m <= 5.0)) fail("free_margin_m must be in [0, 5]");
  if (!(no_return_margin_m >= 0.0 && no_return_margin_m <= 50.0)) fail("no_return_margin_m must be in [0, 50]");
  if (!(no_return_min_seen_s >= 0.0)) fail("no_return_min_seen_s must be >= 0");
  if (!(static_occupied_p > 0.5 && static_occupied_p < 1.0)) fail("static_occupied_p must be in (0.5, 1)");
  if (static_min_hits < 1) fail("static_min_hits must be >= 1");
  if (!(static_max_free_fraction >= 0.0 && static_max_free_fraction <= 1.0))
    fail("static_max_free_fraction must be in [0, 1]");
  if (!(static_radius_m >= 0.0 && static_radius_m <= 2.0)) fail("static_radius_m must be in [0, 2]");
  if (seen_free_min < 1) fail("seen_free_min must be >= 1");
  if (observed_min < 1) fail("observed_min must be >= 1");
  if (!(observed_radius_m >= 0.0 && observed_radius_m <= 5.0)) fail("observed_radius_m must be in [0, 5]");
}

struct EvidenceGrid::Impl {
  Grid grid;
  // Long-term counts per cell (same layout as the MRPT grid), halved
  // together when one saturates so that their ratio stays.
  // Long-term counts per cell, packed so that one ray step touches one
  // cache line of them.
  struct Counts {
    uint16_t occ = 0, free = 0;
  };
  std::vector<Counts> cells;
  /// staticCell() of every cell, kept up to date by every update (a byte
  /// map of its own: isStatic() reads a few neighbours of every foreground
  /// return, and this one stays in cache).
  std::vector<uint8_t> stat;
  /// Static cells per block of kBlock x kBlock cells: isStatic() answers
  /// "no" from these alone where no block it touches holds one (people in
  /// the open, most of its calls).
  static constexpr int kBlockShift = 3;
  std::vector<uint16_t> block_static;
  int blocks_x = 0;
  std::size_t blockOf(int cx, int cy) const {
    return static_cast<std::size_t>(cy >> kBlockShift) * blocks_x + (cx >> kBlockShift);
  }
  void setStatic(std::size_t k, int cx, int cy, bool v) {
    if (stat[k] == v) return;
    stat[k] = v;
    uint16_t& b = block_static[blockOf(cx, cy)];
    b = static_cast<uint16_t>(v ? b + 1 : b - 1);
  }
  EvidenceGridOptions opt;
  Cell l_occ = 0, l_free = 0, thr_occ = 0, thr_free = 0;
  bool has_extent = false;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;

  int nx() const { return static_cast<int>(grid.getSizeX()); }
  int ny() const { return static_cast<int>(grid.getSizeY()); }
  bool cellOf(const Eigen::Vector2d& p, int& cx, int& cy) const {
    if (!has_extent) return false;
    cx = static_cast<int>(std::floor((p.x() - grid.getXMin()) / grid.getResolution()));
    cy = static_cast<int>(std::floor((p.y() - grid.getYMin()) / grid.getResolution()));
    return cx >= 0 && cy >= 0 && cx < nx() && cy < ny();
  }
  std::size_t index(int cx, int cy) const { return static_cast<std::size_t>(cy) * grid.getSizeX() + cx; }

  /// Grows the grid (and the counts) to cover [a0, a1] x [b0, b1].
  void cover(double a0, double a1, double b0, double b1, double res) {
    if (has_extent && a0 >= x0 && a1 <= x1 && b0 >= y0 && b1 <= y1) return;
    // Grow in steps of kGrowM (bounds on multiples of it): range noise at
    // the extremes must not reallocate the grid at every insertion.
    constexpr double kGrowM = 4.0;
    const double n0 = std::floor((has_extent ? std::min(x0, a0) : a0) / kGrowM) * kGrowM;
    const double n1 = std::ceil((has_extent ? std::max(x1, a1) : a1) / kGrowM) * kGrowM;
    const double m0 = std::floor((has_extent ? std::min(y0, b0) : b0) / kGrowM) * kGrowM;
    const double m1 = std::ceil((has_extent ? std::max(y1, b1) : b1) / kGrowM) * kGrowM;
    Grid g(static_cast<float>(std::floor(n0 / res) * res), static_cast<float>(std::ceil(n1 / res) * res),
           static_cast<float>(std::floor(m0 / res) * res), static_cast<float>(std::ceil(m1 / res) * res),
           static_cast<float>(res));
    std::vector<Counts> c(g.getSizeX() * g.getSizeY());
    std::vector<uint8_t> st(c.size(), 0);
    if (has_extent) {
      // Copy the old cells into the new grid (same resolution, aligned).
      const int dx = static_cast<int>(std::lround((grid.getXMin() - g.getXMin()) / res));
      const int dy = static_cast<int>(std::lround((grid.getYMin() - g.getYMin()) / res));
      const auto& old_raw = grid.getRawMap();
      auto* raw = g.getRow(0);
      for (int cy = 0; cy < ny(); ++cy)
        for (int cx = 0; cx < nx(); ++cx) {
          const std::size_t from = index(cx, cy);
          const std::size_t to = static_cast<std::size_t>(cy + dy) * g.getSizeX() + (cx + dx);
          raw[to] = old_raw[from];
          c[to] = cells[from];
          st[to] = stat[from];
        }
    }
    grid = std::move(g);
    cells = std::move(c);
    stat = std::move(st);
    blocks_x = (nx() >> kBlockShift) + 1;
    block_static.assign(static_cast<std::size_t>(blocks_x) * ((ny() >> kBlockShift) + 1), 0);
    for (int cy = 0; cy < ny(); ++cy)
      for (int cx = 0; cx < nx(); ++cx) block_static[blockOf(cx, cy)] += stat[index(cx, cy)];
    x0 = n0;
    x1 = n1;
    y0 = m0;
    y1 = m1;
    has_extent = true;
  }

  static void count(Counts& c, uint16_t Counts::*mine) {
    if (c.*mine == std::numeric_limits<uint16_t>::max()) {
      c.occ = static_cast<uint16_t>(c.occ / 2);
      c.free = static_cast<uint16_t>(c.free / 2);
    }
    ++(c.*mine);
  }

  /// Free evidence from `from` along the ray to `to`, stopping `stop_m` from
  /// `from`; occupied evidence in the cell of `to` when `hit`.
  void ray(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double stop_m, bool hit) {
    const double res = grid.getResolution();
    const double x_min = grid.getXMin(), y_min = grid.getYMin();
    const int w = nx(), h = ny();
    Cell* raw = grid.getRow(0);
    int hx = -1, hy = -1;
    if (hit && cellOf(to, hx, hy)) {
      Grid::updateCell_fast_occupied(static_cast<unsigned>(hx), static_cast<unsigned>(hy), l_occ, thr_occ, raw,
                                     static_cast<unsigned>(w));
      const std::size_t k = index(hx, hy);
      count(cells[k], &Counts::occ);
      setStatic(k, hx, hy, staticCell(k));
    }
    if (stop_m <= 0.0) return;
    traverseGrid(x_min, y_min, res, w, h, from, to, [&](int cx, int cy, double t) {
      if (t + res > stop_m) return false;  // the whole cell must lie before the stop
      if (cx < 0 || cy < 0 || cx >= w || cy >= h) return false;  // left the grid (it holds the sensor)
      if (cx == hx && cy == hy) return false;
      Grid::updateCell_fast_free(static_cast<unsigned>(cx), static_cast<unsigned>(cy), l_free, thr_free, raw,
                                 static_cast<unsigned>(w));
      const std::size_t k = index(cx, cy);
      Counts& c = cells[k];
      count(c, &Counts::free);
      if (stat[k]) setStatic(k, cx, cy, staticCell(k));  // free evidence can only end static-ness
      return true;
    });
  }

  bool staticCell(std::size_t k) const {
    const EvidenceGridOptions& o = opt;
    const int n_occ = cells[k].occ, n_free = cells[k].free;
    if (n_occ < o.static_min_hits) return false;
    if (static_cast<double>(n_free) > o.static_max_free_fraction * (n_occ + n_free)) return false;
    return 1.0 - Grid::l2p(grid.getRawMap()[k]) >= o.static_occupied_p;
  }
};

EvidenceGrid::EvidenceGrid(EvidenceGridOptions options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate("EvidenceGridOptions");
  impl_->opt = options_;
  impl_->l_occ = Grid::p2l(static_cast<float>(options_.p_hit));
  impl_->l_free = Grid::p2l(static_cast<float>(1.0 - options_.p_pass));
  impl_->l_occ = std::max<Cell>(impl_->l_occ, 1);
  impl_->l_free = std::max<Cell>(impl_->l_free, 1);
  impl_->thr_occ = static_cast<Cell>(Grid::OCCGRID_CELLTYPE_MIN + impl_->l_occ);
  impl_->thr_free = static_cast<Cell>(Grid::OCCGRID_CELLTYPE_MAX - impl_->l_free);
}

EvidenceGrid::~EvidenceGrid() = default;
EvidenceGrid::EvidenceGrid(EvidenceGrid&&) noexcept = default;
EvidenceGrid& EvidenceGrid::operator=(EvidenceGrid&&) noexcept = default;

bool EvidenceGrid::wouldInsert(int sensor, const sensors::Scan& scan) const {
  if (sensor < 0 || scan.size() == 0) return false;
  if (static_cast<int>(last_insert_ns_.size()) <= sensor) return true;
  const int64_t last = last_insert_ns_[static_cast<std::size_t>(sensor)];
  return !(last >= 0 && scan.stamp_ns >= last &&
           static_cast<double>(scan.stamp_ns - last) < options_.update_period_s * 1e9);
}

bool EvidenceGrid::insertScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& T, const BackgroundModel* bg) {
  if (!wouldInsert(sensor, scan)) return false;
  if (static_cast<int>(last_insert_ns_.size()) <= sensor) last_insert_ns_.resize(sensor + 1, -1);
  last_insert_ns_[static_cast<std::size_t>(sensor)] = scan.stamp_ns;
  // This insertion's beams: every beam_step-th, starting one further at each
  // insertion of this sensor, so that all beams take turns.
  if (static_cast<int>(turn_.size()) <= sensor) turn_.resize(sensor + 1, 0);
  const std::size_t first = static_cast<std::size_t>(turn_[sensor]++ % options_.beam_step);
  const Eigen::Vector2d origin(T.x, T.y);
  const bool bg_ok = bg && bg->beams() == scan.size();
  rays_.clear();
  double x0 = origin.x(), x1 = origin.x(), y0 = origin.y(), y1 = origin.y();
  for (std::size_t i = first; i < scan.size(); i += static_cast<std::size_t>(options_.beam_step)) {
    const sensors::BeamClass c = scan.beamClass(i);
    double len = 0.0, stop = 0.0;
    bool hit = false;
    if (c == sensors::BeamClass::kReturn) {
      len = scan.ranges_m[i];
      if (len > options_.max_ray_m) continue;
      stop = len - options_.free_margin_m;
      hit = true;
    } else if (c == sensors::BeamClass::kNoReturn && scan.range_max_m > 0 && bg_ok) {
      // Free only up to the nearest surface this beam is known to have: a
      // dark wall that returns in some scans is not cleared by the others.
      // Nothing known about the beam (no background): no evidence at all.
      double limit = static_cast<double>(scan.range_max_m) - options_.no_return_margin_m;
      for (const RangeMode& m : bg->modes(i))
        if (!m.noReturn() && (m.background || m.seen_s >= options_.no_return_min_seen_s))
          limit = std::min(limit, static_cast<double>(m.range_m) - options_.free_margin_m);
      len = stop = std::min(limit, options_.max_ray_m);
      if (len <= 0.0) continue;
    } else {
      continue;
    }
    const double a = scan.angle(i);
    const Eigen::Vector2d end = T * Eigen::Vector2d(len * std::cos(a), len * std::sin(a));
    rays_.push_back({end, stop, hit});
    x0 = std::min(x0, end.x());
    x1 = std::max(x1, end.x());
    y0 = std::min(y0, end.y());
    y1 = std::max(y1, end.y());
  }
  // The grid covers what the sensors reach (not their whole range circle).
  impl_->cover(x0 - 1.0, x1 + 1.0, y0 - 1.0, y1 + 1.0, options_.resolution_m);
  for (const Ray& r : rays_) impl_->ray(origin, r.end, r.stop_m, r.hit);
  ++inserted_;
  return true;
}

bool EvidenceGrid::isStatic(const Eigen::Vector2d& p) const {
  const Impl& g = *impl_;
  if (!g.has_extent) return false;
  const double res = g.grid.getResolution();
  const double gx = (p.x() - g.grid.getXMin()) / res, gy = (p.y() - g.grid.getYMin()) / res;
  const int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  const int k = static_cast<int>(std::ceil(options_.static_radius_m / res));
  // A cell counts when its centre lies within static_radius_m plus half a
  // cell diagonal of p (in cells: squared distances, no roots).
  const double reach = options_.static_radius_m / res + 0.5 * std::sqrt(2.0);
  const double reach2 = reach * reach;
  const int w = g.nx(), h = g.ny();
  const int y_lo = std::max(0, cy - k), y_hi = std::min(h - 1, cy + k);
  const int x_lo = std::max(0, cx - k), x_hi = std::min(w - 1, cx + k);
  if (y_lo > y_hi || x_lo > x_hi) return false;
  bool any = false;  // a static cell in a block the window touches
  for (int by = y_lo >> Impl::kBlockShift; by <= y_hi >> Impl::kBlockShift && !any; ++by)
    for (int bx = x_lo >> Impl::kBlockShift; bx <= x_hi >> Impl::kBlockShift && !any; ++bx)
      any = g.block_static[static_cast<std::size_t>(by) * g.blocks_x + bx] != 0;
  if (!any) return false;
  for (int y = y_lo; y <= y_hi; ++y) {
    const double dy = y + 0.5 - gy;
    for (int x = x_lo; x <= x_hi; ++x) {
      const double dx = x + 0.5 - gx;
      if (dx * dx + dy * dy <= reach2 && g.stat[g.index(x, y)]) return true;
    }
  }
  return false;
}

bool EvidenceGrid::seenFree(const Eigen::Vector2d& p) const { return freeHits(p) >= options_.seen_free_min; }

bool EvidenceGrid::observedEnough(const Eigen::Vector2d& p) const {
  // The cells within observed_radius_m of p: a ray's free evidence stops
  // free_margin_m short of its return and only every beam_step-th beam is
  // inserted, so the cells of a surface and just in front of or behind it
  // (where a detection on it is centred) are observed by their neighbours.
  const Impl& g = *impl_;
  int cx, cy;
  if (!g.cellOf(p, cx, cy)) return false;
  const double res = g.grid.getResolution();
  const int k = static_cast<int>(std::ceil(options_.observed_radius_m / res));
  const double reach2 = std::pow(options_.observed_radius_m / res, 2);
  int n = 0;
  for (int y = std::max(0, cy - k); y <= std::min(g.ny() - 1, cy + k); ++y)
    for (int x = std::max(0, cx - k); x <= std::min(g.nx() - 1, cx + k); ++x) {
      const double dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy > reach2) continue;
      const auto& c = g.cells[g.index(x, y)];
      n += static_cast<int>(c.occ) + static_cast<int>(c.free);
      if (n >= options_.observed_min) return true;
    }
  return false;
}

bool EvidenceGrid::neverSeenFree(const Eigen::Vector2d& p) const { return observedEnough(p) && !seenFree(p); }

double EvidenceGrid::occupancy(const Eigen::Vector2d& p) const {
  int cx, cy;
  if (!impl_->cellOf(p, cx, cy)) return 0.5;
  return 1.0 - impl_->grid.getCell(cx, cy);
}

int EvidenceGrid::occupiedHits(const Eigen::Vector2d& p) const {
  int cx, cy;
  return impl_->cellOf(p, cx, cy) ? impl_->cells[impl_->index(cx, cy)].occ : 0;
}

int EvidenceGrid::freeHits(const Eigen::Vector2d& p) const {
  int cx, cy;
  return impl_->cellOf(p, cx, cy) ? impl_->cells[impl_->index(cx, cy)].free : 0;
}

bool EvidenceGrid::empty() const { return !impl_->has_extent; }
int EvidenceGrid::sizeX() const { return impl_->has_extent ? impl_->nx() : 0; }
int EvidenceGrid::sizeY() const { return impl_->has_extent ? impl_->ny() : 0; }

int64_t EvidenceGrid::staticCells() const {
  int64_t n = 0;
  for (uint8_t c : impl_->stat) n += c;
  return n;
}

void EvidenceGrid::saveGridmap(const std::string& path) const {
  if (empty()) throw InputError(path + ": the evidence grid is empty (no scan inserted)");
  if (!mrpt_module::api().save_gridmap_raw(path, impl_->grid.spec(), impl_->grid.getRawMap()))
    throw InputError(path + ": cannot create the evidence grid file");
}

std::vector<uint8_t> EvidenceGrid::toGrey() const {
  const Impl& g = *impl_;
  if (!g.has_extent) return {};
  const int w = g.nx(), h = g.ny();
  std::vector<uint8_t> img(static_cast<std::size_t>(w) * h, 205);
  for (int cy = 0; cy < h; ++cy)
    for (int cx = 0; cx < w; ++cx) {
      const std::size_t k = g.index(cx, cy);
      uint8_t v = 205;
      if (g.stat[k]) v = 0;
      else if (g.cells[k].occ + g.cells[k].free > 0) v = (1.0 - Grid::l2p(g.grid.getRawMap()[k])) > 0.5 ? 100 : 254;
      img[static_cast<std::size_t>(h - 1 - cy) * w + cx] = v;
    }
  return img;
}

}  // namespace laflector::mapping
