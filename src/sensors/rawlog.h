#pragma once
/// @file MRPT rawlogs of CObservation2DRangeScan: a writer (fixtures, export);
/// the reader is openRecording(). MRPT headers stay in rawlog.cpp.
///
/// Angle model: MRPT spreads N beams evenly over `aperture`, from -aperture/2
/// (rightToLeft, counter-clockwise) or +aperture/2 (clockwise), in the frame
/// of `sensorPose`. Our model is angle_min + i * increment, so:
///   increment = ±aperture / (N - 1),  angle_min = sensorPose.yaw ∓ aperture / 2.
/// The writer puts an asymmetric scan's offset into sensorPose.yaw so the
/// round trip is exact; the reader adds sensorPose.yaw (x, y, z, pitch and roll
/// are ignored). Beams flagged invalid whose range looks like a return are
/// read as NaN (no return). MRPT stores no range_min (read as 0) and integer
/// intensities (rounded on write).
///
/// Both live in liblaflector_mrpt.so (mrpt_module/api.h), loaded on first use.

#include <memory>
#include <string>

#include "sensors/scan.h"

namespace laflector::sensors {

class RawlogWriter {
 public:
  /// Creates/truncates `path`, gzip-compressed (as MRPT tools write them)
  /// unless `compress` is false; throws Error when it cannot be written.
  explicit RawlogWriter(const std::string& path, bool compress = true);
  ~RawlogWriter();
  RawlogWriter(const RawlogWriter&) = delete;
  RawlogWriter& operator=(const RawlogWriter&) = delete;

  /// Appends one scan as a CObservation2DRangeScan observation; the sensor
  /// label is `label`, or the scan's sensor name when empty; the timestamp is
  /// scan.stamp_ns (MRPT keeps 100 ns resolution).
  void write(const Scan& scan, const std::string& label = "");
  void close();

 private:
  void* impl_ = nullptr;  ///< mrpt_module's writer
};

}  // namespace laflector::sensors
