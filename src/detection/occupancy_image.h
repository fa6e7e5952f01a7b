#pragma once
/// @file The scan drawn as an occupancy image, the input of the PeTra-style
/// network (CnnDetector) and of its training data (the one function both use).
///
/// Geometry: a width_px x height_px image at resolution_m per pixel. Pixel
/// (row, col) covers x in [x0_m + col*res, x0_m + (col+1)*res) and
/// y in [y0_m + row*res, y0_m + (row+1)*res) in the sensor frame (x forward,
/// y left): columns run along x, rows along y. A pixel is 1 where at least one
/// point falls in it, else 0.
///
/// Window (where the image sits around the sensor):
/// - centred: the sensor in the middle, as PeTra does (256 px at 2 cm =
///   +-2.56 m around the sensor);
/// - forward: x from -forward_margin_m to width*res - margin, y centred; a
///   sensor that sees only ahead (86 deg, 180 deg) would waste the half of a
///   centred image behind it, so this doubles the range covered ahead;
/// - auto (default): forward when every beam of the scan lies within
///   +-(90 deg + 2 deg), else centred.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "detection/cnn_options.h"
#include "sensors/scan.h"

namespace laflector::detection {

/// Where one image lies in the sensor frame.
struct ImageGeometry {
  double x0_m = 0.0, y0_m = 0.0;  ///< sensor-frame corner of pixel (0, 0) [m]
  double resolution_m = 0.02;
  int width_px = 256, height_px = 256;

  /// Pixel of a sensor-frame point; false when outside the image.
  bool toPixel(const Eigen::Vector2d& p, int& row, int& col) const;
  /// Sensor-frame position of a (fractional) pixel centre.
  Eigen::Vector2d toPoint(double row, double col) const {
    return {x0_m + (col + 0.5) * resolution_m, y0_m + (row + 0.5) * resolution_m};
  }
};

/// The window the options choose for this scan (auto looks at its beam angles).
ImageGeometry imageGeometry(const sensors::Scan& scan, const OccupancyImageOptions& options);

/// Draws points (sensor frame) into a CV_8U image of the geometry: 1 where
/// a point falls, else 0. Points outside are left out.
cv::Mat renderOccupancy(const std::vector<Eigen::Vector2d>& points, const ImageGeometry& g);

/// Discs of radius_m around each centre (sensor frame), CV_8U 1 inside (a
/// pixel is inside when its centre is within the radius): training targets.
cv::Mat renderDiscs(const std::vector<Eigen::Vector2d>& centres, double radius_m, const ImageGeometry& g);

}  // namespace laflector::detection
