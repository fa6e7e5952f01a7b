/// @file MRPT rawlogs: the reader and writer are in liblaflector_mrpt.so
/// (mrpt_module/rawlog_impl.cpp), so that the apps do not load MRPT's
/// libraries unless they read or write one.

#include "sensors/rawlog.h"

#include "mrpt_module/client.h"
#include "sensors/odometry.h"
#include "sensors/recording_sources.h"

namespace laflector::sensors {

RawlogWriter::RawlogWriter(const std::string& path, bool compress)
    : impl_(mrpt_module::api().rawlog_writer_open(path, compress)) {}

RawlogWriter::~RawlogWriter() {
  if (!impl_) return;
  try {
    close();
  } catch (...) {  // a destructor does not throw; close() reports
  }
  mrpt_module::api().rawlog_writer_free(impl_);
}

void RawlogWriter::write(const Scan& scan, const std::string& label) {
  mrpt_module::api().rawlog_writer_write(impl_, scan, label);
}

void RawlogWriter::close() { mrpt_module::api().rawlog_writer_close(impl_); }

std::unique_ptr<ScanSource> openRawlog(const std::string& path, const SourceOptions& options) {
  return mrpt_module::api().open_rawlog(path, options);
}

void readRawlogOdometry(const std::string& path, const OdometryReadOptions& options, OdometryLog& log) {
  mrpt_module::api().read_rawlog_odometry(path, options, log);
}

}  // namespace laflector::sensors
