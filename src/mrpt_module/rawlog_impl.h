#pragma once
/// @file The MRPT rawlog reader and writer inside liblaflector_mrpt.so (the
/// apps reach them through sensors/rawlog.h and openRecording()).

#include <memory>
#include <string>

#include "sensors/odometry.h"
#include "sensors/scan_source.h"

namespace laflector::sensors {

std::unique_ptr<ScanSource> openRawlogImpl(const std::string& path, const SourceOptions& options);
void readRawlogOdometryImpl(const std::string& path, const OdometryReadOptions& options, OdometryLog& log);

/// sensors::RawlogWriter's implementation (see sensors/rawlog.h).
class RawlogWriterImpl {
 public:
  RawlogWriterImpl(const std::string& path, bool compress);
  ~RawlogWriterImpl();
  void write(const Scan& scan, const std::string& label);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laflector::sensors
