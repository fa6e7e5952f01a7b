#pragma once
/// @file ROS 1 serialisation of what a robot publishes about its own motion,
/// for the simulator's scans.bag: nav_msgs/Odometry on /odom and
/// tf2_msgs/TFMessage on /tf (odom -> base) and /tf_static (base -> each
/// LiDAR). 2D poses: z = 0, rotation about z.

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/pose2.h"

namespace laflector::sim {

inline constexpr const char* kRos1OdometryType = "nav_msgs/Odometry";
inline constexpr const char* kRos1OdometryMd5 = "cd5e73d190d741a2f92e81eda573aca7";
inline constexpr const char* kRos1TfMessageType = "tf2_msgs/TFMessage";
inline constexpr const char* kRos1TfMessageMd5 = "94810edda583a504dfda3829e70d7eec";
/// The message definitions (with dependencies) rosbag stores in connection records.
extern const char* const kRos1OdometryDefinition;
extern const char* const kRos1TfMessageDefinition;

/// One transform T_parent_child at a stamp.
struct StampedTransform {
  int64_t stamp_ns = 0;
  std::string parent, child;
  geometry::Pose2 T_parent_child;
};

/// nav_msgs/Odometry: header (seq, stamp, frame_id = parent), child_frame_id,
/// pose T_parent_child with a diagonal covariance (x, y, yaw variances;
/// the 3D entries z, roll, pitch get 1e6), twist (vx forward, wz) in the child
/// frame with a diagonal covariance.
std::vector<uint8_t> encodeRos1Odometry(const StampedTransform& pose, uint32_t seq, double vx_mps, double wz_radps,
                                        double pose_var_xy, double pose_var_yaw, double twist_var_v,
                                        double twist_var_w);
/// tf2_msgs/TFMessage with every transform (header seq 0).
std::vector<uint8_t> encodeRos1TfMessage(const std::vector<StampedTransform>& transforms);

}  // namespace laflector::sim
