/// @file liblaflector_mrpt.so: the implementation of mrpt_module/api.h, the
/// one place MRPT's maps, observations and ICP and OpenCV's image codecs are
/// linked (see api.h for why). Loaded by mrpt_module/client.cpp.

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/slam/CICP.h>
#include <opencv2/imgcodecs.hpp>

#include <cstring>

#include "common/error.h"
#include "mrpt_module/api.h"
#include "mrpt_module/rawlog_impl.h"

namespace laflector::mrpt_module {
namespace {

using Grid = mrpt::maps::COccupancyGridMap2D;

bool saveGrid(const std::string& path, const Grid& grid) {
  mrpt::io::CFileGZOutputStream f;
  if (!f.open(path)) return false;
  auto arch = mrpt::serialization::archiveFrom(f);
  arch << grid;
  return true;
}

bool saveGridmapCells(const std::string& path, const GridmapSpec& s, const std::vector<GridmapCell>& cells,
                      bool by_position) {
  Grid grid(s.x_min, s.x_max, s.y_min, s.y_max, s.res);
  for (const GridmapCell& c : cells) {
    const int cx = by_position ? grid.x2idx(c.x) : static_cast<int>(c.x);
    const int cy = by_position ? grid.y2idx(c.y) : static_cast<int>(c.y);
    if (cx < 0 || cy < 0 || cx >= static_cast<int>(grid.getSizeX()) || cy >= static_cast<int>(grid.getSizeY())) continue;
    grid.setCell(cx, cy, c.p_free);
  }
  return saveGrid(path, grid);
}

bool saveGridmapRaw(const std::string& path, const GridmapSpec& s, const std::vector<int8_t>& raw) {
  Grid grid(s.x_min, s.x_max, s.y_min, s.y_max, s.res);
  if (raw.size() != static_cast<std::size_t>(grid.getSizeX()) * grid.getSizeY())
    throw Error(path + ": " + std::to_string(raw.size()) + " cells for a " + std::to_string(grid.getSizeX()) + " x " +
                std::to_string(grid.getSizeY()) + " grid");
  static_assert(sizeof(Grid::cellType) == sizeof(int8_t), "MRPT built with 8-bit occupancy cells");
  if (!raw.empty()) std::memcpy(grid.getRow(0), raw.data(), raw.size());
  return saveGrid(path, grid);
}

GridmapData loadGridmap(const std::string& path) {
  Grid grid;
  {
    mrpt::io::CFileGZInputStream f;
    if (!f.open(path)) throw InputError(path + ": cannot open");
    auto arch = mrpt::serialization::archiveFrom(f);
    arch >> grid;
  }
  GridmapData d;
  d.x_min = grid.getXMin();
  d.y_min = grid.getYMin();
  d.res = grid.getResolution();
  d.size_x = grid.getSizeX();
  d.size_y = grid.getSizeY();
  d.p_free.resize(static_cast<std::size_t>(d.size_x) * d.size_y);
  for (unsigned cy = 0; cy < d.size_y; ++cy)
    for (unsigned cx = 0; cx < d.size_x; ++cx)
      d.p_free[static_cast<std::size_t>(cy) * d.size_x + cx] = grid.getCell(static_cast<int>(cx), static_cast<int>(cy));
  return d;
}

void* pointsNew() { return new mrpt::maps::CSimplePointsMap(); }
void pointsFree(void* p) { delete static_cast<mrpt::maps::CSimplePointsMap*>(p); }
void pointsAssign(void* p, const float* xy, std::size_t n) {
  auto& m = *static_cast<mrpt::maps::CSimplePointsMap*>(p);
  m.clear();
  m.reserve(n);
  for (std::size_t i = 0; i < n; ++i) m.insertPointFast(xy[2 * i], xy[2 * i + 1], 0.0f);
  m.mark_as_modified();
}

void* icpNew(const IcpOptions& o) {
  auto* icp = new mrpt::slam::CICP();
  auto& c = icp->options;
  if (o.levenberg_marquardt) c.ICP_algorithm = *o.levenberg_marquardt ? mrpt::slam::icpLevenbergMarquardt : mrpt::slam::icpClassic;
  if (o.max_iterations) c.maxIterations = *o.max_iterations;
  if (o.threshold_dist) c.thresholdDist = *o.threshold_dist;
  if (o.threshold_ang) c.thresholdAng = *o.threshold_ang;
  if (o.alfa) c.ALFA = *o.alfa;
  if (o.smallest_threshold_dist) c.smallestThresholdDist = *o.smallest_threshold_dist;
  if (o.only_unique_robust) c.onlyUniqueRobust = *o.only_unique_robust;
  if (o.skip_cov_calculation) c.skip_cov_calculation = *o.skip_cov_calculation;
  if (o.skip_quality_calculation) c.skip_quality_calculation = *o.skip_quality_calculation;
  if (o.corresponding_points_decimation) c.corresponding_points_decimation = *o.corresponding_points_decimation;
  return icp;
}
void icpFree(void* icp) { delete static_cast<mrpt::slam::CICP*>(icp); }
IcpResult icpAlign(void* icp_handle, const void* ref, const void* cur, double x0, double y0, double phi0,
                   bool with_info) {
  auto& icp = *static_cast<mrpt::slam::CICP*>(icp_handle);
  const auto* m1 = static_cast<const mrpt::maps::CSimplePointsMap*>(ref);
  const auto* m2 = static_cast<const mrpt::maps::CSimplePointsMap*>(cur);
  IcpResult r;
  mrpt::poses::CPosePDF::Ptr pdf;
  if (with_info) {
    mrpt::slam::CICP::TReturnInfo info;
    pdf = icp.Align(m1, m2, mrpt::poses::CPose2D(x0, y0, phi0), info);
    r.goodness = info.goodness;
    r.iterations = info.nIterations;
  } else {
    pdf = icp.Align(m1, m2, mrpt::poses::CPose2D(x0, y0, phi0));
  }
  const mrpt::poses::CPose2D e = pdf->getMeanVal();
  r.x = e.x();
  r.y = e.y();
  r.phi = e.phi();
  return r;
}

void* rawlogWriterOpen(const std::string& path, bool compress) { return new sensors::RawlogWriterImpl(path, compress); }
void rawlogWriterWrite(void* w, const sensors::Scan& s, const std::string& label) {
  static_cast<sensors::RawlogWriterImpl*>(w)->write(s, label);
}
void rawlogWriterClose(void* w) { static_cast<sensors::RawlogWriterImpl*>(w)->close(); }
void rawlogWriterFree(void* w) { delete static_cast<sensors::RawlogWriterImpl*>(w); }

bool imageWrite(const std::string& path, const cv::Mat& image) { return cv::imwrite(path, image); }
void imageRead(const std::string& path, int flags, cv::Mat& out) { out = cv::imread(path, flags); }

const Api kApi = [] {
  Api a;
  a.abi = kAbiVersion;
  a.open_rawlog = &sensors::openRawlogImpl;
  a.read_rawlog_odometry = &sensors::readRawlogOdometryImpl;
  a.rawlog_writer_open = &rawlogWriterOpen;
  a.rawlog_writer_write = &rawlogWriterWrite;
  a.rawlog_writer_close = &rawlogWriterClose;
  a.rawlog_writer_free = &rawlogWriterFree;
  a.save_gridmap_cells = &saveGridmapCells;
  a.save_gridmap_raw = &saveGridmapRaw;
  a.load_gridmap = &loadGridmap;
  a.points_new = &pointsNew;
  a.points_free = &pointsFree;
  a.points_assign = &pointsAssign;
  a.icp_new = &icpNew;
  a.icp_free = &icpFree;
  a.icp_align = &icpAlign;
  a.image_write = &imageWrite;
  a.image_read = &imageRead;
  return a;
}();

}  // namespace
}  // namespace laflector::mrpt_module

extern "C" __attribute__((visibility("default"))) const laflector::mrpt_module::Api* laflector_mrpt_module_api() {
  return &laflector::mrpt_module::kApi;
}
