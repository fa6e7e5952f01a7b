#include "mapping/static_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <opencv2/core/mat.hpp>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_ flags only: the codecs are mrpt_module's

#include "common/error.h"
#include "common/strict_yaml.h"
#include "mapping/grid_ray.h"
#include "mrpt_module/client.h"

namespace laflector::mapping {

namespace {
constexpr uint8_t kGreyOccupied = 0, kGreyFree = 254, kGreyUnknown = 205;
}

struct StaticMap::Impl {
  StaticMapOptions options;
  double x_min = 0, y_min = 0, res = 0.05;
  int nx = 0, ny = 0;
  std::vector<uint8_t> cells;  // CellState, row-major from (x_min, y_min)

  void init(double x0, double x1, double y0, double y1, const StaticMapOptions& o) {
    options = o;
    res = o.resolution_m;
    // Bounds on multiples of the resolution, as MRPT keeps them.
    x_min = std::floor(x0 / res) * res;
    y_min = std::floor(y0 / res) * res;
    nx = std::max(1, static_cast<int>(std::ceil((x1 - x_min) / res - 1e-9)));
    ny = std::max(1, static_cast<int>(std::ceil((y1 - y_min) / res - 1e-9)));
    cells.assign(static_cast<std::size_t>(nx) * ny, static_cast<uint8_t>(CellState::kUnknown));
  }
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < nx && cy < ny; }
  CellState at(int cx, int cy) const {
    return inside(cx, cy) ? static_cast<CellState>(cells[static_cast<std::size_t>(cy) * nx + cx]) : CellState::kUnknown;
  }
  Eigen::Vector2d centre(int cx, int cy) const { return {x_min + (cx + 0.5) * res, y_min + (cy + 0.5) * res}; }

  /// Visits the cells the segment a->b crosses (mapping/grid_ray.h).
  template <typename Fn>
  void traverse(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Fn&& fn) const {
    traverseGrid(x_min, y_min, res, nx, ny, a, b, std::forward<Fn>(fn));
  }

  /// The MRPT grid of this map (mrpt_module: setSize to the bounds, then
  /// setCell at every known cell's centre).
  void toMrpt(mrpt_module::GridmapSpec& spec, std::vector<mrpt_module::GridmapCell>& out) const {
    spec = {static_cast<float>(x_min), static_cast<float>(x_min + nx * res), static_cast<float>(y_min),
            static_cast<float>(y_min + ny * res), static_cast<float>(res)};
    for (int cy = 0; cy < ny; ++cy) {
      for (int cx = 0; cx < nx; ++cx) {
        const CellState s = at(cx, cy);
        if (s == CellState::kUnknown) continue;
        const Eigen::Vector2d c = centre(cx, cy);
        out.push_back({c.x(), c.y(), s == CellState::kFree ? 1.0f : 0.0f});
      }
    }
  }
  void fromMrpt(const mrpt_module::GridmapData& g, const StaticMapOptions& o) {
    options = o;
    res = g.res;
    options.resolution_m = res;
    x_min = g.x_min;
    y_min = g.y_min;
    nx = static_cast<int>(g.size_x);
    ny = static_cast<int>(g.size_y);
    cells.assign(static_cast<std::size_t>(nx) * ny, 0);
    for (int cy = 0; cy < ny; ++cy) {
      for (int cx = 0; cx < nx; ++cx) {
        const std::size_t k = static_cast<std::size_t>(cy) * nx + cx;
        const double p_occ = 1.0 - g.p_free[k];
        CellState s = CellState::kUnknown;
        if (p_occ > o.occupied_thresh) s = CellState::kOccupied;
        else if (p_occ < o.free_thresh) s = CellState::kFree;
        cells[k] = static_cast<uint8_t>(s);
      }
    }
  }
};

StaticMap::StaticMap() : impl_(std::make_unique<Impl>()) {}
StaticMap::~StaticMap() = default;
StaticMap::StaticMap(StaticMap&&) noexcept = default;
StaticMap& StaticMap::operator=(StaticMap&&) noexcept = default;
StaticMap::StaticMap(const StaticMap& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
StaticMap& StaticMap::operator=(const StaticMap& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}

StaticMap StaticMap::blank(double x0, double x1, double y0, double y1, const StaticMapOptions& o) {
  StaticMap m;
  m.impl_->init(x0, x1, y0, y1, o);
  return m;
}

StaticMap StaticMap::build(const std::vector<SensorBackground>& sensors, const StaticMapOptions& o) {
  if (!(o.resolution_m > 0)) throw ConfigError("StaticMapOptions: resolution_m must be > 0");
  // Extent: sensors, background ends and open-space clearance ends.
  struct Ray {
    Eigen::Vector2d from, free_end;
    std::vector<Eigen::Vector2d> hits;
  };
  std::vector<Ray> rays;
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  auto grow = [&](const Eigen::Vector2d& p) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  };
  for (const SensorBackground& s : sensors) {
    if (!s.model) continue;
    const Eigen::Vector2d origin = s.T_site_sensor.translation();
    grow(origin);
    for (std::size_t i = 0; i < s.model->beams(); ++i) {
      const std::vector<float> bg = s.model->backgroundRanges(i);
      if (bg.empty()) continue;
      const double a = s.model->beamAngle(i);
      const Eigen::Vector2d dir_site = s.T_site_sensor.rotation() * Eigen::Vector2d(std::cos(a), std::sin(a));
      Ray ray;
      ray.from = origin;
      double free_to;
      if (std::isinf(bg.front())) {
        free_to = std::min<double>(s.model->rangeMaxM() - o.open_space_clearance_m, o.max_ray_m);
      } else {
        free_to = std::min<double>(bg.front(), o.max_ray_m);
      }
      if (free_to <= 0) continue;
      ray.free_end = origin + dir_site * free_to;
      grow(ray.free_end);
      for (float r : bg) {
        if (std::isinf(r) || r > o.max_ray_m) continue;
        ray.hits.push_back(origin + dir_site * static_cast<double>(r));
        grow(ray.hits.back());
      }
      rays.push_back(std::move(ray));
    }
  }
  StaticMap m;
  if (rays.empty()) return m;
  m.impl_->init(x0 - o.margin_m, x1 + o.margin_m, y0 - o.margin_m, y1 + o.margin_m, o);
  Impl& g = *m.impl_;
  std::vector<uint32_t> occ(g.cells.size(), 0), pass(g.cells.size(), 0);
  for (const Ray& ray : rays) {
    // Cells within 1.5 cells of the end are not counted as passed through:
    // a ray grazing a wall ends next to the cells its neighbours hit.
    const double stop = (ray.free_end - ray.from).norm() - 1.5 * g.res;
    g.traverse(ray.from, ray.free_end, [&](int cx, int cy, double t) {
      if (t > stop) return false;
      if (g.inside(cx, cy)) ++pass[static_cast<std::size_t>(cy) * g.nx + cx];
      return true;
    });
    for (const auto& h : ray.hits) {
      int cx, cy;
      if (m.cellOf(h, cx, cy)) ++occ[static_cast<std::size_t>(cy) * g.nx + cx];
    }
  }
  // Surfaces are continuous: the nearest background points of consecutive
  // beams that are close are joined, so that a wall has no gaps a ray could
  // slip through where its line falls between two rows of cells.
  for (std::size_t k = 1; k < rays.size(); ++k) {
    const Ray& a = rays[k - 1];
    const Ray& b = rays[k];
    if (a.hits.empty() || b.hits.empty() || a.from != b.from) continue;
    const Eigen::Vector2d& p = a.hits.front();
    const Eigen::Vector2d& q = b.hits.front();
    if ((p - q).norm() > o.connect_max_m) continue;
    g.traverse(p, q, [&](int cx, int cy, double) {
      if (g.inside(cx, cy)) ++occ[static_cast<std::size_t>(cy) * g.nx + cx];
      return true;
    });
  }
  for (std::size_t k = 0; k < g.cells.size(); ++k) {
    CellState s = CellState::kUnknown;
    if (occ[k] > 0 && occ[k] >= o.occupied_ratio * (occ[k] + pass[k])) s = CellState::kOccupied;
    else if (pass[k] > 0) s = CellState::kFree;
    g.cells[k] = static_cast<uint8_t>(s);
  }
  return m;
}

bool StaticMap::empty() const { return impl_->cells.empty(); }
int StaticMap::sizeX() const { return impl_->nx; }
int StaticMap::sizeY() const { return impl_->ny; }
double StaticMap::resolution() const { return impl_->res; }
double StaticMap::xMin() const { return impl_->x_min; }
double StaticMap::yMin() const { return impl_->y_min; }
double StaticMap::xMax() const { return impl_->x_min + impl_->nx * impl_->res; }
double StaticMap::yMax() const { return impl_->y_min + impl_->ny * impl_->res; }
const StaticMapOptions& StaticMap::options() const { return impl_->options; }

CellState StaticMap::cell(int cx, int cy) const { return impl_->at(cx, cy); }
void StaticMap::setCell(int cx, int cy, CellState s) {
  if (impl_->inside(cx, cy)) impl_->cells[static_cast<std::size_t>(cy) * impl_->nx + cx] = static_cast<uint8_t>(s);
}
bool StaticMap::cellOf(const Eigen::Vector2d& p, int& cx, int& cy) const {
  cx = static_cast<int>(std::floor((p.x() - impl_->x_min) / impl_->res));
  cy = static_cast<int>(std::floor((p.y() - impl_->y_min) / impl_->res));
  return impl_->inside(cx, cy);
}
CellState StaticMap::stateAt(const Eigen::Vector2d& p) const {
  int cx, cy;
  return cellOf(p, cx, cy) ? impl_->at(cx, cy) : CellState::kUnknown;
}

bool StaticMap::isStatic(const Eigen::Vector2d& p) const {
  if (empty()) return false;
  const Impl& g = *impl_;
  const double r = g.options.static_radius_m;
  int c0x, c0y, c1x, c1y;
  cellOf(p - Eigen::Vector2d(r, r), c0x, c0y);
  cellOf(p + Eigen::Vector2d(r, r), c1x, c1y);
  for (int cy = c0y; cy <= c1y; ++cy) {
    for (int cx = c0x; cx <= c1x; ++cx) {
      if (g.at(cx, cy) != CellState::kOccupied) continue;
      // Distance from p to the cell's square.
      const double lx = g.x_min + cx * g.res, ly = g.y_min + cy * g.res;
      const double dx = std::max({lx - p.x(), 0.0, p.x() - (lx + g.res)});
      const double dy = std::max({ly - p.y(), 0.0, p.y() - (ly + g.res)});
      if (dx * dx + dy * dy <= r * r) return true;
    }
  }
  return false;
}

bool StaticMap::isFree(const Eigen::Vector2d& p) const {
  return stateAt(p) == CellState::kFree && !isStatic(p);
}

bool StaticMap::isBlocked(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  if (empty()) return false;
  const Impl& g = *impl_;
  const double len = (to - from).norm();
  const double m = g.options.blocked_end_margin_m;
  bool blocked = false;
  g.traverse(from, to, [&](int cx, int cy, double t) {
    if (t + g.res < m || t > len - m) return true;
    if (g.at(cx, cy) == CellState::kOccupied) {
      blocked = true;
      return false;
    }
    return true;
  });
  return blocked;
}

double StaticMap::rayCast(const Eigen::Vector2d& from, const Eigen::Vector2d& toward, double max_m) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (empty()) return inf;
  const Impl& g = *impl_;
  const Eigen::Vector2d d = toward - from;
  if (d.norm() < 1e-12) return inf;
  const Eigen::Vector2d end = from + d.normalized() * max_m;
  double hit = inf;
  g.traverse(from, end, [&](int cx, int cy, double t) {
    if (t + g.res < g.options.blocked_end_margin_m) return true;
    if (g.at(cx, cy) == CellState::kOccupied) {
      hit = t;
      return false;
    }
    return true;
  });
  return hit;
}

int64_t StaticMap::count(CellState s) const {
  return std::count(impl_->cells.begin(), impl_->cells.end(), static_cast<uint8_t>(s));
}

std::vector<uint8_t> StaticMap::toGrey() const {
  const Impl& g = *impl_;
  std::vector<uint8_t> img(g.cells.size());
  for (int cy = 0; cy < g.ny; ++cy) {
    for (int cx = 0; cx < g.nx; ++cx) {
      const CellState s = g.at(cx, cy);
      img[static_cast<std::size_t>(g.ny - 1 - cy) * g.nx + cx] =
          s == CellState::kOccupied ? kGreyOccupied : s == CellState::kFree ? kGreyFree : kGreyUnknown;
    }
  }
  return img;
}

void StaticMap::saveGridmap(const std::string& path) const {
  mrpt_module::GridmapSpec spec;
  std::vector<mrpt_module::GridmapCell> cells;
  impl_->toMrpt(spec, cells);
  if (!mrpt_module::api().save_gridmap_cells(path, spec, cells, true)) throw Error("cannot write " + path);
}

StaticMap StaticMap::loadGridmap(const std::string& path, const StaticMapOptions& o) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": file not found");
  mrpt_module::GridmapData grid;
  try {
    grid = mrpt_module::api().load_gridmap(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": not an MRPT occupancy grid (.gridmap.gz): " + std::string(e.what()).substr(0, 200));
  }
  StaticMap m;
  m.impl_->fromMrpt(grid, o);
  return m;
}

void StaticMap::saveRosMap(const std::string& yaml_path, const std::string& image_name) const {
  const Impl& g = *impl_;
  const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
  const std::string image_path = (dir / image_name).string();
  std::vector<uint8_t> grey = toGrey();
  const cv::Mat img(g.ny, g.nx, CV_8UC1, grey.data());
  if (!mrpt_module::writeImage(image_path, img)) throw Error("cannot write " + image_path);
  std::ofstream f(yaml_path);
  f.precision(10);
  f << "image: " << image_name << "\n"
    << "resolution: " << g.res << "\n"
    << "origin: [" << g.x_min << ", " << g.y_min << ", 0.0]\n"
    << "negate: 0\n"
    << "occupied_thresh: " << g.options.occupied_thresh << "\n"
    << "free_thresh: " << g.options.free_thresh << "\n";
  if (!f) throw Error("cannot write " + yaml_path);
}

StaticMap StaticMap::loadRosMap(const std::string& yaml_path, const StaticMapOptions& o) {
  StrictMap y(loadYamlFile(yaml_path), yaml_path);
  const std::string image = y.get<std::string>("image");
  const double res = y.get<double>("resolution");
  const std::vector<double> origin = y.get<std::vector<double>>("origin");
  const int negate = y.get<int>("negate", 0);
  StaticMapOptions opts = o;
  opts.occupied_thresh = y.get<double>("occupied_thresh", o.occupied_thresh);
  opts.free_thresh = y.get<double>("free_thresh", o.free_thresh);
  const std::string mode = y.get<std::string>("mode", "trinary");
  y.finish();
  if (!(res > 0)) throw ConfigError(yaml_path + ": resolution must be > 0");
  if (origin.size() != 3) throw ConfigError(yaml_path + ": origin must be [x, y, yaw]");
  if (std::abs(origin[2]) > 1e-9) throw ConfigError(yaml_path + ": a rotated origin (yaw != 0) is not supported");
  if (mode != "trinary") throw ConfigError(yaml_path + ": only mode 'trinary' is supported");
  std::filesystem::path ip(image);
  if (ip.is_relative()) ip = std::filesystem::path(yaml_path).parent_path() / ip;
  const cv::Mat img = mrpt_module::readImage(ip.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw InputError(yaml_path + ": cannot read image " + ip.string());
  opts.resolution_m = res;
  StaticMap m;
  m.impl_->options = opts;
  m.impl_->res = res;
  m.impl_->x_min = origin[0];
  m.impl_->y_min = origin[1];
  m.impl_->nx = img.cols;
  m.impl_->ny = img.rows;
  m.impl_->cells.assign(static_cast<std::size_t>(img.cols) * img.rows, 0);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double p = img.at<uint8_t>(r, c);
      const double occ = negate ? p / 255.0 : (255.0 - p) / 255.0;
      CellState s = CellState::kUnknown;
      if (occ > opts.occupied_thresh) s = CellState::kOccupied;
      else if (occ < opts.free_thresh) s = CellState::kFree;
      m.setCell(c, img.rows - 1 - r, s);
    }
  }
  return m;
}

StaticMap StaticMap::load(const std::string& path, const StaticMapOptions& o) {
  auto ends = [&](const std::string& suf) {
    return path.size() >= suf.size() && path.compare(path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends(".gridmap.gz") || ends(".gridmap")) return loadGridmap(path, o);
  if (ends(".yaml") || ends(".yml")) return loadRosMap(path, o);
  throw InputError(path + ": unknown map format (expected .gridmap.gz or map_server .yaml)");
}

}  // namespace laflector::mapping
