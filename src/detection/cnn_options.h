#pragma once
/// @file Options of the occupancy-image network detector (CnnDetector) and
/// of its image, in a header without OpenCV so that option structs can
/// embed them.

#include <string>

namespace laflector::detection {

/// Where the occupancy image sits around the sensor (see occupancy_image.h).
enum class ImageWindow { kAuto, kCentred, kForward };

/// "auto", "centred", "forward"; anything else is a ConfigError naming `where`.
ImageWindow imageWindowFromString(const std::string& s, const std::string& where);
std::string imageWindowName(ImageWindow w);

struct OccupancyImageOptions {
  double resolution_m = 0.02;    ///< pixel size [m] (PeTra: 2 cm)
  int width_px = 256;            ///< columns (along x); a multiple of 4 for the network
  int height_px = 256;           ///< rows (along y); a multiple of 4
  ImageWindow window = ImageWindow::kAuto;
  double forward_margin_m = 0.10;  ///< forward window: room behind the sensor [m]

  void validate(const std::string& where) const;
};

/// Options of CnnDetector besides its model file and minimum score, which
/// are LearnedDetectorOptions (`model`, `min_score`) as for every learned
/// detector. The model: ONNX, input 1x1xHxW float occupancy, output
/// 1x1xHxW leg probability; default defaultModelPath("cnn") =
/// maps/models/petra_cnn.onnx of the source tree.
struct CnnOptions {
  /// Pixels with a leg probability above this form leg blobs.
  double threshold = 0.5;
  /// Blobs with fewer pixels are dropped (a leg disc is ~80 px at 2 cm).
  int min_blob_px = 6;
  /// Leg blobs whose centres are closer than this are one person [m].
  double leg_pair_max_m = 0.5;
  /// Likelihood factor of a blob without a partner (one leg occluded, or
  /// both legs in one blob).
  double single_leg_factor = 0.6;
  /// Each person is moved back along the ray from the sensor by this much:
  /// the legs' visible fronts are seen, the body centre lies behind them; 0.03
  /// m is the mean radial offset measured on the training part of
  /// person_following_outdoor with 0 (-0.027 m) [m].
  double center_offset_m = 0.03;
  /// true: draw every return of the scan; false: the returns the front end
  /// kept (DetectorContext::kept_beams: the foreground with a background
  /// model, every return without one).
  bool draw_whole_scan = false;
  /// OpenCV threads for the network (cv::setNumThreads, process-wide); 0 = leave as is.
  int threads = 1;
  OccupancyImageOptions image;

  void validate(const std::string& where) const;
};

}  // namespace laflector::detection
