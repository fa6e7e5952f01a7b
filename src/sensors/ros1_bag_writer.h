#pragma once
/// @file Writes sensor_msgs/LaserScan messages into a ROS 1 bag (format 2.0,
/// uncompressed, bz2 or lz4 chunks, with index), readable by rosbag and by
/// our reader.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sensors/odometry.h"
#include "sensors/scan.h"

namespace laflector::sensors {

struct Ros1BagWriterOptions {
  /// Chunk compression: "none" (default), "bz2" or "lz4" (LZ4 frame, as roslz4).
  std::string compression = "none";
  /// A chunk is closed once its uncompressed data exceeds this (rosbag's default).
  std::size_t chunk_threshold_bytes = 768 * 1024;
};

class Ros1BagWriter {
 public:
  /// Creates/truncates `path`; throws Error when it cannot be written.
  explicit Ros1BagWriter(const std::string& path, const Ros1BagWriterOptions& options = {});
  ~Ros1BagWriter();  ///< closes (writes the index) if close() was not called
  Ros1BagWriter(const Ros1BagWriter&) = delete;
  Ros1BagWriter& operator=(const Ros1BagWriter&) = delete;

  /// Appends one scan on `topic` (header.stamp = scan.header_stamp_ns, or
  /// stamp_ns when 0; record time = scan.record_stamp_ns, or stamp_ns when 0).
  void write(const std::string& topic, const Scan& scan, const std::string& frame_id);
  /// Appends one message of any type on `topic`: `msg` is its ROS 1
  /// serialisation, `type`/`md5`/`definition` go into the connection header
  /// (taken from the first message on the topic), recorded at record_stamp_ns.
  /// `latching`: the connection is marked latched (e.g. /tf_static).
  void writeMessage(const std::string& topic, const std::string& type, const std::string& md5,
                    const std::string& definition, int64_t record_stamp_ns, const std::vector<uint8_t>& msg,
                    bool latching = false);
  /// Appends one nav_msgs/Odometry (header.stamp = header_stamp_ns, or
  /// stamp_ns when 0; record time = record_stamp_ns, or stamp_ns when 0).
  void writeOdometry(const std::string& topic, const OdometrySample& odom);
  /// Appends one tf2_msgs/TFMessage (/tf or /tf_static) recorded at `record_ns`.
  void writeTf(const std::string& topic, const std::vector<FrameTransform>& tfs, int64_t record_ns);
  /// Writes chunk info, connection records and the index; idempotent.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laflector::sensors
