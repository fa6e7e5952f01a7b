#include "detection/occupancy_image.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace laflector::detection {

ImageWindow imageWindowFromString(const std::string& s, const std::string& where) {
  if (s == "auto") return ImageWindow::kAuto;
  if (s == "centred") return ImageWindow::kCentred;
  if (s == "forward") return ImageWindow::kForward;
  throw ConfigError(where + ": window must be auto, centred or forward, not '" + s + "'");
}

std::string imageWindowName(ImageWindow w) {
  switch (w) {
    case ImageWindow::kAuto: return "auto";
    case ImageWindow::kCentred: return "centred";
    case ImageWindow::kForward: return "forward";
  }
  return "auto";
}

void OccupancyImageOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (!(resolution_m > 0.001 && resolution_m < 1.0)) fail("resolution_m must be in (0.001, 1) m");
  if (width_px < 16 || width_px > 4096 || width_px % 4 != 0) fail("width_px must be a multiple of 4 in [16, 4096]");
  if (height_px < 16 || height_px > 4096 || height_px % 4 != 0) fail("height_px must be a multiple of 4 in [16, 4096]");
  if (!(forward_margin_m >= 0 && forward_margin_m < width_px * resolution_m)) fail("forward_margin_m must be in [0, image width)");
}

bool ImageGeometry::toPixel(const Eigen::Vector2d& p, int& row, int& col) const {
  const double c = std::floor((p.x() - x0_m) / resolution_m);
  const double r = std::floor((p.y() - y0_m) / resolution_m);
  if (!(c >= 0 && c < width_px && r >= 0 && r < height_px)) return false;  // also rejects NaN
  row = static_cast<int>(r);
  col = static_cast<int>(c);
  return true;
}

namespace {
bool looksForward(const sensors::Scan& scan) {
  if (scan.size() == 0) return false;
  const double a0 = scan.angle(0), a1 = scan.angle(scan.size() - 1);
  const double limit = (90.0 + 2.0) * M_PI / 180.0;
  return std::max(std::abs(a0), std::abs(a1)) <= limit;
}
}  // namespace

ImageGeometry imageGeometry(const sensors::Scan& scan, const OccupancyImageOptions& o) {
  ImageGeometry g;
  g.resolution_m = o.resolution_m;
  g.width_px = o.width_px;
  g.height_px = o.height_px;
  const bool forward = o.window == ImageWindow::kForward || (o.window == ImageWindow::kAuto && looksForward(scan));
  g.x0_m = forward ? -o.forward_margin_m : -0.5 * o.width_px * o.resolution_m;
  g.y0_m = -0.5 * o.height_px * o.resolution_m;
  return g;
}

cv::Mat renderOccupancy(const std::vector<Eigen::Vector2d>& points, const ImageGeometry& g) {
  cv::Mat img = cv::Mat::zeros(g.height_px, g.width_px, CV_8U);
  int r = 0, c = 0;
  for (const auto& p : points) {
    if (g.toPixel(p, r, c)) img.at<uint8_t>(r, c) = 1;
  }
  return img;
}

cv::Mat renderDiscs(const std::vector<Eigen::Vector2d>& centres, double radius_m, const ImageGeometry& g) {
  cv::Mat img = cv::Mat::zeros(g.height_px, g.width_px, CV_8U);
  const double rad_px = radius_m / g.resolution_m;
  for (const auto& p : centres) {
    const double pc = (p.x() - g.x0_m) / g.resolution_m - 0.5;  // fractional pixel-centre coordinates
    const double pr = (p.y() - g.y0_m) / g.resolution_m - 0.5;
    const int c0 = std::max(0, static_cast<int>(std::floor(pc - rad_px)));
    const int c1 = std::min(g.width_px - 1, static_cast<int>(std::ceil(pc + rad_px)));
    const int r0 = std::max(0, static_cast<int>(std::floor(pr - rad_px)));
    const int r1 = std::min(g.height_px - 1, static_cast<int>(std::ceil(pr + rad_px)));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if ((r - pr) * (r - pr) + (c - pc) * (c - pc) <= rad_px * rad_px) img.at<uint8_t>(r, c) = 1;
      }
    }
  }
  return img;
}

}  // namespace laflector::detection
