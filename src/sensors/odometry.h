#pragma once
/// @file A moving platform's odometry as recordings and LCM carry it: one
/// planar pose sample model (nav_msgs/Odometry, /tf odom -> base,
/// CObservationOdometry, laflector_lcm.odometry_t all become it), the static
/// transforms that place sensors on the platform, and a reader over every
/// recording format.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/skip_counter.h"
#include "geometry/pose2.h"
#include "sensors/scan.h"

namespace laflector::sensors {

/// One odometry sample: the platform (child frame) in the odometry frame.
struct OdometrySample {
  int64_t stamp_ns = 0;          ///< on the clock the reader was asked for [ns]
  int64_t header_stamp_ns = 0;   ///< the message's own stamp [ns], 0 if none
  int64_t record_stamp_ns = 0;   ///< record time [ns], 0 if none
  std::string frame_id;          ///< parent (odometry) frame, e.g. "odom"
  std::string child_frame_id;    ///< platform frame, e.g. "base_link"
  geometry::Pose2 T_odom_base;   ///< the platform in the odometry frame
  double vx_mps = 0.0;           ///< forward velocity, child frame [m/s]
  double vy_mps = 0.0;           ///< leftward velocity, child frame [m/s]
  double wz_radps = 0.0;         ///< yaw rate [rad/s]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, yaw); zero = unknown
};

/// One transform of a /tf or /tf_static message (planar part).
struct FrameTransform {
  int64_t stamp_ns = 0;  ///< header stamp [ns]
  std::string parent;    ///< frame ids without a leading '/'
  std::string child;
  geometry::Pose2 T_parent_child;
};

/// Yaw of a unit quaternion (x, y, z, w) [rad]; the planar part of a 3D
/// orientation. Not normalised quaternions are normalised first.
double yawOfQuaternion(double qx, double qy, double qz, double qw);

/// ROS 1 type names (the old tf/tfMessage has the wire format of tf2_msgs/TFMessage).
inline constexpr const char* kRos1OdometryType = "nav_msgs/Odometry";
inline constexpr const char* kRos1TfType = "tf2_msgs/TFMessage";
inline constexpr const char* kRos1OldTfType = "tf/tfMessage";
inline constexpr const char* kRos2OdometryType = "nav_msgs/msg/Odometry";
inline constexpr const char* kRos2TfType = "tf2_msgs/msg/TFMessage";

/// Decoders (bounds-checked, never throw; false with `error` on bad bytes).
/// Non-finite poses are errors: a NaN pose would move every sensor to NaN.
bool decodeRos1Odometry(const uint8_t* data, std::size_t size, OdometrySample& out, std::string& error);
bool decodeRos1Tf(const uint8_t* data, std::size_t size, std::vector<FrameTransform>& out, std::string& error);
bool decodeCdrOdometry(const uint8_t* data, std::size_t size, OdometrySample& out, std::string& error);
bool decodeCdrTf(const uint8_t* data, std::size_t size, std::vector<FrameTransform>& out, std::string& error);
/// Encoders (tests, fixtures, the simulator's bags).
std::vector<uint8_t> encodeRos1Odometry(const OdometrySample& s, uint32_t header_seq);
std::vector<uint8_t> encodeRos1Tf(const std::vector<FrameTransform>& tfs);
std::vector<uint8_t> encodeCdrOdometry(const OdometrySample& s);
std::vector<uint8_t> encodeCdrTf(const std::vector<FrameTransform>& tfs);

struct OdometryReadOptions {
  /// The site's platform.odometry: a nav_msgs/Odometry topic, "/tf", a rawlog
  /// sensor label, an LCM channel. Empty: no odometry (only the static
  /// transforms are read).
  std::string topic;
  std::string odom_frame = "odom";  ///< for /tf: the parent frame
  std::string base_frame;           ///< for /tf: the child frame; empty = the first child of odom_frame seen
  Clock clock = Clock::kHeaderStamp;
  bool quiet = false;
};

/// A recording's odometry, in stamp order, and its static transforms.
struct OdometryLog {
  std::string source;  ///< e.g. "nav_msgs/Odometry on /odom of ROS 1 bag x.bag"
  std::vector<OdometrySample> samples;
  /// /tf_static transforms (the latest of each parent/child pair), frame ids
  /// without leading '/'.
  std::vector<FrameTransform> static_transforms;
  /// Frame id of each scan topic (first scan's header), topic -> frame_id.
  std::vector<std::pair<std::string, std::string>> scan_frames;
  SkipCounter skips;   ///< bad, duplicated or out-of-order samples
};

/// Reads the odometry (and static transforms) of a recording. Throws
/// InputError naming the recording and the topics it has when `topic` is
/// not there, or the format cannot carry odometry.
OdometryLog readOdometry(const std::string& path, const OdometryReadOptions& options);

/// T_base_frame through a chain of static transforms from `base` to
/// `frame` (either direction along each link); nullopt when not connected.
std::optional<geometry::Pose2> lookupStatic(const std::vector<FrameTransform>& tfs, const std::string& base,
                                            const std::string& frame);

}  // namespace laflector::sensors
