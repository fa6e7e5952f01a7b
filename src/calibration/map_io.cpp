#include "calibration/map_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_ flags only: the codecs are mrpt_module's
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/strict_yaml.h"
#include "mrpt_module/client.h"

namespace laflector::calibration {
namespace fs = std::filesystem;
using geometry::Pose2;

FloorPlan loadFloorPlan(const std::string& yaml_path) {
  StrictMap m(loadYamlFile(yaml_path), yaml_path);
  const std::string image = m.get<std::string>("image");
  FloorPlan plan;
  plan.resolution_m = m.get<double>("resolution");
  const std::vector<double> origin = m.get<std::vector<double>>("origin");
  const int negate = m.get<int>("negate", 0);
  const double occ_th = m.get<double>("occupied_thresh", 0.65);
  m.get<double>("free_thresh", 0.196);
  m.get<std::string>("mode", "trinary");
  m.finish();
  if (origin.size() != 3) throw ConfigError(yaml_path + ": 'origin' must be [x, y, yaw]");
  if (!(plan.resolution_m > 0)) throw ConfigError(yaml_path + ": 'resolution' must be positive");
  fs::path img_path = image;
  if (img_path.is_relative()) img_path = fs::path(yaml_path).parent_path() / img_path;
  const cv::Mat img = mrpt_module::readImage(img_path.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw InputError(yaml_path + ": cannot read image '" + img_path.string() + "'");
  const Pose2 T_site_map(origin[0], origin[1], origin[2]);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double v = img.at<uint8_t>(r, c) / 255.0;
      const double occ = negate ? v : 1.0 - v;
      if (occ <= occ_th) continue;
      // Row 0 is the top of the image (largest y).
      const Eigen::Vector2d p((c + 0.5) * plan.resolution_m, (img.rows - 1 - r + 0.5) * plan.resolution_m);
      plan.occupied_m.push_back(T_site_map * p);
    }
  }
  return plan;
}

FusedMapFiles writeFusedMap(const std::vector<const StaticEnvironment*>& envs, const std::vector<Pose2>& T,
                            const std::string& dir, double res) {
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (std::size_t s = 0; s < envs.size(); ++s) {
    lo = lo.cwiseMin(T[s].translation());
    hi = hi.cwiseMax(T[s].translation());
    for (const auto& p : envs[s]->points) {
      const Eigen::Vector2d q = T[s] * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  lo -= Eigen::Vector2d(1, 1);
  hi += Eigen::Vector2d(1, 1);
  const int W = static_cast<int>(std::ceil((hi.x() - lo.x()) / res));
  const int H = static_cast<int>(std::ceil((hi.y() - lo.y()) / res));
  // 0 unknown, 1 free, 2 occupied.
  std::vector<uint8_t> cells(static_cast<std::size_t>(W) * H, 0);
  auto at = [&](const Eigen::Vector2d& p) -> uint8_t* {
    const int c = static_cast<int>((p.x() - lo.x()) / res), r = static_cast<int>((p.y() - lo.y()) / res);
    if (c < 0 || r < 0 || c >= W || r >= H) return nullptr;
    return &cells[static_cast<std::size_t>(r) * W + c];
  };
  for (std::size_t s = 0; s < envs.size(); ++s) {
    const StaticEnvironment& e = *envs[s];
    for (std::size_t b = 0; b < e.beams(); ++b) {
      const float rng = e.static_range_m[b];
      if (std::isnan(rng)) continue;
      const double a = e.angle_min_rad + static_cast<double>(b) * e.angle_increment_rad;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      for (double t = 0.0; t < rng - res; t += 0.5 * res) {
        uint8_t* c = at(T[s] * (dir * t));
        if (c && *c == 0) *c = 1;
      }
    }
  }
  for (std::size_t s = 0; s < envs.size(); ++s) {
    for (const auto& p : envs[s]->points) {
      if (uint8_t* c = at(T[s] * p)) *c = 2;
    }
  }
  fs::create_directories(dir);
  FusedMapFiles files{(fs::path(dir) / "map.png").string(), (fs::path(dir) / "map.yaml").string(),
                      (fs::path(dir) / "map.gridmap.gz").string()};
  cv::Mat img(H, W, CV_8UC1);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const uint8_t v = cells[static_cast<std::size_t>(r) * W + c];
      img.at<uint8_t>(H - 1 - r, c) = v == 2 ? 0 : v == 1 ? 254 : 205;
    }
  }
  if (!mrpt_module::writeImage(files.png, img)) throw InputError("cannot write " + files.png);
  std::ofstream y(files.yaml);
  y << "image: map.png\nresolution: " << res << "\norigin: [" << lo.x() << ", " << lo.y()
    << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (!y) throw InputError("cannot write " + files.yaml);

  // The same grid for MRPT (cell value = probability of being free).
  const mrpt_module::GridmapSpec spec{static_cast<float>(lo.x()), static_cast<float>(lo.x() + W * res),
                                     static_cast<float>(lo.y()), static_cast<float>(lo.y() + H * res),
                                     static_cast<float>(res)};
  std::vector<mrpt_module::GridmapCell> grid_cells;
  grid_cells.reserve(static_cast<std::size_t>(W) * H);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const uint8_t v = cells[static_cast<std::size_t>(r) * W + c];
      grid_cells.push_back({static_cast<double>(c), static_cast<double>(r), v == 2 ? 0.0f : v == 1 ? 1.0f : 0.5f});
    }
  }
  if (!mrpt_module::api().save_gridmap_cells(files.gridmap, spec, grid_cells, false))
    throw InputError("cannot write " + files.gridmap);
  return files;
}

void writeOverlayPng(const std::vector<const StaticEnvironment*>& envs, const std::vector<std::string>& names,
                     const std::vector<Pose2>& T, const std::string& path, int max_side_px,
                     const std::vector<SensorQuality>* quality) {
  // The alternatives worth drawing: not ruled out by people, 3 per sensor.
  std::vector<std::vector<Pose2>> alts(envs.size());
  std::vector<std::string> notes;
  if (quality) {
    for (std::size_t s = 0; s < envs.size() && s < quality->size(); ++s) {
      const SensorQuality& q = (*quality)[s];
      for (const auto& h : q.alternatives) {
        if (!h.ruled_out_by_people && q.ambiguous && alts[s].size() < 3) alts[s].push_back(h.T_site_sensor);
      }
      if (!q.pinned && !q.well_constrained) {
        std::string v = q.verdict.empty() ? "not well constrained" : q.verdict;
        for (auto& c : v) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        notes.push_back(names[s] + " " + v + (alts[s].empty() ? "" : " (other poses drawn with '?')") +
                        (q.advice.empty() ? "" : ": " + q.advice));
      }
    }
  }
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  auto extend = [&](const StaticEnvironment& env, const Pose2& Ts) {
    lo = lo.cwiseMin(Ts.translation());
    hi = hi.cwiseMax(Ts.translation());
    for (const auto& p : env.points) {
      lo = lo.cwiseMin(Ts * p);
      hi = hi.cwiseMax(Ts * p);
    }
  };
  for (std::size_t s = 0; s < envs.size(); ++s) {
    extend(*envs[s], T[s]);
    for (const auto& a : alts[s]) extend(*envs[s], a);
  }
  lo -= Eigen::Vector2d(0.5, 0.5);
  hi += Eigen::Vector2d(0.5, 0.5);
  const double span = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double ppm = max_side_px / span;  // pixels per metre
  const int text_h = 22 * static_cast<int>(notes.size());
  const int W = static_cast<int>((hi.x() - lo.x()) * ppm) + 1;
  const int H_map = static_cast<int>((hi.y() - lo.y()) * ppm) + 1;
  const int H = H_map + text_h;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>((p.x() - lo.x()) * ppm), static_cast<int>((hi.y() - p.y()) * ppm));
  };
  for (double x = std::ceil(lo.x()); x <= hi.x(); x += 1.0) {
    cv::line(img, px({x, lo.y()}), px({x, hi.y()}), cv::Scalar(232, 232, 232), 1);
  }
  for (double y = std::ceil(lo.y()); y <= hi.y(); y += 1.0) {
    cv::line(img, px({lo.x(), y}), px({hi.x(), y}), cv::Scalar(232, 232, 232), 1);
  }
  const cv::Scalar palette[] = {{200, 80, 0},  {0, 120, 240}, {40, 160, 40},  {0, 0, 200},
                                {160, 60, 160}, {0, 180, 200}, {120, 120, 0}, {90, 90, 90}};
  auto pale = [](const cv::Scalar& c) {
    return cv::Scalar(c[0] + 0.65 * (255 - c[0]), c[1] + 0.65 * (255 - c[1]), c[2] + 0.65 * (255 - c[2]));
  };
  // Alternatives first (pale, underneath), then the chosen poses.
  for (std::size_t s = 0; s < envs.size(); ++s) {
    const cv::Scalar col = pale(palette[s % 8]);
    for (const auto& a : alts[s]) {
      for (const auto& p : envs[s]->points) cv::circle(img, px(a * p), 1, col, cv::FILLED);
    }
  }
  for (std::size_t s = 0; s < envs.size(); ++s) {
    const cv::Scalar col = palette[s % 8];
    for (const auto& p : envs[s]->points) cv::circle(img, px(T[s] * p), 1, col, cv::FILLED);
  }
  for (std::size_t s = 0; s < envs.size(); ++s) {
    const cv::Scalar col = palette[s % 8];
    for (const auto& a : alts[s]) {
      const cv::Point c = px(a.translation());
      cv::circle(img, c, 6, col, 1);
      cv::line(img, c, px(a * Eigen::Vector2d(0.5, 0.0)), col, 1);
      cv::putText(img, names[s] + "?", c + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1, cv::LINE_AA);
    }
    const cv::Point c = px(T[s].translation());
    cv::circle(img, c, 6, col, 2);
    cv::line(img, c, px(T[s] * Eigen::Vector2d(0.5, 0.0)), col, 2);
    cv::putText(img, names[s], c + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1, cv::LINE_AA);
    cv::putText(img, names[s], cv::Point(10, 20 + 20 * static_cast<int>(s)), cv::FONT_HERSHEY_SIMPLEX, 0.55, col, 2,
                cv::LINE_AA);
  }
  // 1 m scale bar.
  cv::line(img, cv::Point(10, H_map - 15), cv::Point(10 + static_cast<int>(ppm), H_map - 15), cv::Scalar(0, 0, 0), 2);
  cv::putText(img, "1 m", cv::Point(14 + static_cast<int>(ppm), H_map - 10), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (std::size_t k = 0; k < notes.size(); ++k) {
    cv::putText(img, notes[k], cv::Point(10, H_map + 16 + 22 * static_cast<int>(k)), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  if (!mrpt_module::writeImage(path, img)) throw InputError("cannot write " + path);
}

}  // namespace laflector::calibration
