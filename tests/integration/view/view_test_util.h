#pragma once
// Pixel helpers of the view tests: colours near a pixel, X screen dumps.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "testing/test_util.h"

namespace laflector::view {

/// Pixels within `radius` of `at` whose colour is within `tol` (sum of
/// absolute BGR differences) of `c`.
inline int colorNear(const cv::Mat& img, cv::Point at, const cv::Scalar& c, int radius = 6, int tol = 40) {
  int n = 0;
  for (int y = at.y - radius; y <= at.y + radius; ++y)
    for (int x = at.x - radius; x <= at.x + radius; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const auto p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c[0]) + std::abs(p[1] - c[1]) + std::abs(p[2] - c[2]) <= tol) ++n;
    }
  return n;
}

/// Reads an XWD (X window dump, ZPixmap, 24/32 bpp) as BGR.
inline cv::Mat readXwd(const std::string& path) {
  const std::string d = testing::readFile(path);
  if (d.size() < 100) return {};
  auto u32 = [&](std::size_t i) {
    const auto* b = reinterpret_cast<const unsigned char*>(d.data()) + 4 * i;
    return (uint32_t(b[0]) << 24) | (uint32_t(b[1]) << 16) | (uint32_t(b[2]) << 8) | b[3];
  };
  const uint32_t header = u32(0), w = u32(4), h = u32(5), byte_order = u32(7), bpp = u32(11), bpl = u32(12);
  const uint32_t ncolors = u32(19);
  const std::size_t off = header + 12u * ncolors;
  // Xvfb's 24-bit screen: 3 bytes per pixel, rows bytes_per_line apart.
  const uint32_t step = bpp / 8;
  if (step < 3 || off + std::size_t(bpl) * h > d.size()) return {};
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const auto* p = reinterpret_cast<const unsigned char*>(d.data()) + off + y * bpl + step * x;
      // LSB first: B, G, R, pad.
      img.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x)) =
          byte_order == 0 ? cv::Vec3b(p[0], p[1], p[2]) : cv::Vec3b(p[3], p[2], p[1]);
    }
  return img;
}

/// The window on an X screen dump: its non-black part (Xvfb with no window
/// manager draws no decorations).
inline cv::Rect windowOnScreen(const cv::Mat& screen) {
  cv::Mat grey, mask;
  cv::cvtColor(screen, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 8, 255, cv::THRESH_BINARY);
  return cv::boundingRect(mask);
}

}  // namespace laflector::view
