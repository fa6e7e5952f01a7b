#pragma once
/// @file What LaFlector takes from MRPT's maps, observations and ICP and from
/// OpenCV's image codecs, behind one module loaded on first use
/// (liblaflector_mrpt.so, dlopen()ed by mrpt_module/client.h).
///
/// Why: those libraries pull in ~300 shared libraries (OpenGL, GDAL, DICOM,
/// ffmpeg, ...). Linked into an app, the dynamic loader resolves them all at
/// every start, ~0.2 s of CPU and ~80 MB of resident memory before main();
/// laflector-tracker on a minute of a site needs none of it unless it reads
/// a rawlog, matches scans (moving platform, a sensor that did not settle)
/// or writes a map or a picture. Only this table crosses the boundary; the
/// module and the apps are built by the same build (same compiler and
/// standard library), so C++ types pass as they are.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cv {
class Mat;
}
namespace laflector::sensors {
class ScanSource;
struct SourceOptions;
struct OdometryReadOptions;
struct OdometryLog;
struct Scan;
}  // namespace laflector::sensors

namespace laflector::mrpt_module {

/// Bumped whenever Api changes (the loader refuses another module's table).
inline constexpr int kAbiVersion = 1;

/// The arguments of COccupancyGridMap2D(x_min, x_max, y_min, y_max, res)
/// (MRPT rounds the bounds to the resolution itself).
struct GridmapSpec {
  float x_min = 0, x_max = 0, y_min = 0, y_max = 0, res = 0.05f;
};
/// One cell value (probability of being free) set by setCell(): at cell
/// (x, y), or at the cell of the site-frame point (x, y) when by_position.
struct GridmapCell {
  double x = 0, y = 0;
  float p_free = 0.5f;
};
/// A grid as read back: getCell(cx, cy) of every cell, row-major from (x_min, y_min).
struct GridmapData {
  float x_min = 0, y_min = 0, res = 0;
  unsigned size_x = 0, size_y = 0;
  std::vector<float> p_free;
};

/// mrpt::slam::CICP::TConfigParams fields; unset ones keep MRPT's default.
struct IcpOptions {
  std::optional<bool> levenberg_marquardt;  ///< ICP_algorithm: icpLevenbergMarquardt / icpClassic
  std::optional<unsigned> max_iterations;
  std::optional<double> threshold_dist, threshold_ang, alfa, smallest_threshold_dist;
  std::optional<bool> only_unique_robust, skip_cov_calculation, skip_quality_calculation;
  std::optional<unsigned> corresponding_points_decimation;
};
struct IcpResult {
  double x = 0, y = 0, phi = 0;  ///< the aligned pose (CPosePDF mean)
  double goodness = 0;           ///< TReturnInfo (when asked for)
  unsigned iterations = 0;
};

struct Api {
  int abi = 0;

  // MRPT rawlogs (sensors/rawlog.h, sensors/recording_sources.h).
  std::unique_ptr<sensors::ScanSource> (*open_rawlog)(const std::string& path, const sensors::SourceOptions& options);
  void (*read_rawlog_odometry)(const std::string& path, const sensors::OdometryReadOptions& options,
                               sensors::OdometryLog& log);
  void* (*rawlog_writer_open)(const std::string& path, bool compress);  ///< throws Error
  void (*rawlog_writer_write)(void* writer, const sensors::Scan& scan, const std::string& label);
  void (*rawlog_writer_close)(void* writer);
  void (*rawlog_writer_free)(void* writer);

  // MRPT occupancy grids (.gridmap.gz).
  /// A grid of `spec` (0.5 everywhere), every cell of `cells` set (cells
  /// outside the grid skipped), written gzip-compressed; false when the file
  /// cannot be created.
  bool (*save_gridmap_cells)(const std::string& path, const GridmapSpec& spec, const std::vector<GridmapCell>& cells,
                             bool by_position);
  /// A grid of `spec` whose raw log-odds cells (8 bits, row-major) are `raw`.
  bool (*save_gridmap_raw)(const std::string& path, const GridmapSpec& spec, const std::vector<int8_t>& raw);
  /// Throws InputError when the file cannot be opened, std::exception when it is not a grid.
  GridmapData (*load_gridmap)(const std::string& path);

  // Point maps and ICP (mrpt::maps::CSimplePointsMap, mrpt::slam::CICP).
  void* (*points_new)();
  void (*points_free)(void* points);
  /// clear(), reserve(n), insertPointFast(x, y, 0) for each, mark_as_modified().
  void (*points_assign)(void* points, const float* xy, std::size_t n);
  void* (*icp_new)(const IcpOptions& options);
  void (*icp_free)(void* icp);
  /// icp.Align(reference, current, CPose2D(x0, y0, phi0)[, info]).
  IcpResult (*icp_align)(void* icp, const void* reference, const void* current, double x0, double y0, double phi0,
                         bool with_info);

  // OpenCV image codecs (cv::imwrite / cv::imread).
  bool (*image_write)(const std::string& path, const cv::Mat& image);
  void (*image_read)(const std::string& path, int flags, cv::Mat& out);
};

}  // namespace laflector::mrpt_module

/// The module's one exported symbol.
extern "C" const laflector::mrpt_module::Api* laflector_mrpt_module_api();
