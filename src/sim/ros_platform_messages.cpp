#include "sim/ros_platform_messages.h"

#include <cmath>

#include "sensors/byte_io.h"

namespace laflector::sim {
namespace {

using sensors::detail::ByteWriter;

void writeString(ByteWriter& w, const std::string& s) {
  w.write(static_cast<uint32_t>(s.size()));
  w.writeString(s);
}

void writeHeader(ByteWriter& w, uint32_t seq, int64_t stamp_ns, const std::string& frame_id) {
  if (stamp_ns < 0) stamp_ns = 0;
  w.write(seq);
  w.write(static_cast<uint32_t>(stamp_ns / 1000000000LL));
  w.write(static_cast<uint32_t>(stamp_ns % 1000000000LL));
  writeString(w, frame_id);
}

/// translation (x, y, 0) then the quaternion (x, y, z, w) of a rotation by yaw about z.
void writePose(ByteWriter& w, const geometry::Pose2& p) {
  w.write(p.x);
  w.write(p.y);
  w.write(0.0);
  w.write(0.0);
  w.write(0.0);
  w.write(std::sin(0.5 * p.yaw));
  w.write(std::cos(0.5 * p.yaw));
}

void writeCovariance(ByteWriter& w, double a, double b, double c, double d, double e, double f) {
  const double diag[6] = {a, b, c, d, e, f};
  for (int i = 0; i < 36; ++i) w.write(i % 7 == 0 ? diag[i / 7] : 0.0);
}

}  // namespace

const char* const kRos1OdometryDefinition =
    "Header header\n"
    "string child_frame_id\n"
    "geometry_msgs/PoseWithCovariance pose\n"
    "geometry_msgs/TwistWithCovariance twist\n"
    "\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/PoseWithCovariance\n"
    "Pose pose\n"
    "float64[36] covariance\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Pose\n"
    "Point position\n"
    "Quaternion orientation\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Point\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Quaternion\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n"
    "float64 w\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/TwistWithCovariance\n"
    "Twist twist\n"
    "float64[36] covariance\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Twist\n"
    "Vector3  linear\n"
    "Vector3  angular\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Vector3\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n";

const char* const kRos1TfMessageDefinition =
    "geometry_msgs/TransformStamped[] transforms\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/TransformStamped\n"
    "Header header\n"
    "string child_frame_id\n"
    "Transform transform\n"
    "\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Transform\n"
    "Vector3 translation\n"
    "Quaternion rotation\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Vector3\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n"
    "\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Quaternion\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n"
    "float64 w\n";

std::vector<uint8_t> encodeRos1Odometry(const StampedTransform& p, uint32_t seq, double vx, double wz,
                                        double var_xy, double var_yaw, double var_v, double var_w) {
  std::vector<uint8_t> out;
  ByteWriter w(out);
  writeHeader(w, seq, p.stamp_ns, p.parent);
  writeString(w, p.child);
  writePose(w, p.T_parent_child);
  writeCovariance(w, var_xy, var_xy, 1e6, 1e6, 1e6, var_yaw);
  for (double v : {vx, 0.0, 0.0, 0.0, 0.0, wz}) w.write(v);
  writeCovariance(w, var_v, var_v, 1e6, 1e6, 1e6, var_w);
  return out;
}

std::vector<uint8_t> encodeRos1TfMessage(const std::vector<StampedTransform>& transforms) {
  std::vector<uint8_t> out;
  ByteWriter w(out);
  w.write(static_cast<uint32_t>(transforms.size()));
  for (const auto& t : transforms) {
    writeHeader(w, 0, t.stamp_ns, t.parent);
    writeString(w, t.child);
    // geometry_msgs/Transform: Vector3 translation then Quaternion rotation (same layout as Pose).
    writePose(w, t.T_parent_child);
  }
  return out;
}

}  // namespace laflector::sim
