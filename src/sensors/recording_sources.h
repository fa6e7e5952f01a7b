#pragma once
/// @file The readers behind openRecording() (internal; use openRecording).

#include <memory>
#include <string>

#include "sensors/scan_source.h"

namespace laflector::sensors {

/// A ROS 1 bag 2.0, or a zip archive holding one (`.bag.zip`).
std::unique_ptr<ScanSource> openRos1Bag(const std::string& path, const SourceOptions& options);
/// A ROS 1 bag already in memory (fuzzing, tests); `name` is used in messages.
std::unique_ptr<ScanSource> openRos1BagBuffer(std::vector<uint8_t> bytes, const std::string& name,
                                              const SourceOptions& options);
/// A rosbag2 folder (metadata.yaml + sqlite3 .db3 files), or one .db3 file.
std::unique_ptr<ScanSource> openRos2Bag(const std::string& path, const SourceOptions& options);
/// An MRPT rawlog (CObservation2DRangeScan observations).
std::unique_ptr<ScanSource> openRawlog(const std::string& path, const SourceOptions& options);
/// An LCM log of laflector_lcm.scan_t events.
std::unique_ptr<ScanSource> openLcmLog(const std::string& path, const SourceOptions& options);

/// The .db3 files of a rosbag2 (checking metadata.yaml where there is one:
/// compressed or non-sqlite bags are refused); throws InputError.
std::vector<std::string> ros2DbFiles(const std::string& path);
/// "file:<absolute path>?immutable=1" with URI escapes, for sqlite3_open_v2.
std::string ros2SqliteUri(const std::string& path);

struct OdometryReadOptions;
struct OdometryLog;
/// readOdometry() of a rosbag2 / an MRPT rawlog (CObservationOdometry whose
/// sensorLabel is options.topic, any label when it is "odometry" or empty).
void readRos2Odometry(const std::string& path, const OdometryReadOptions& options, OdometryLog& log);
void readRawlogOdometry(const std::string& path, const OdometryReadOptions& options, OdometryLog& log);

}  // namespace laflector::sensors
