#include "sensors/lcm_odometry_codec.h"

#include <cmath>
#include <cstdint>

#include "common/time.h"

namespace laflector::sensors {

laflector_lcm::odometry_t toLcm(const OdometrySample& s) {
  laflector_lcm::odometry_t m{};
  m.utime = nsToUtime(s.stamp_ns);
  m.frame_id = s.frame_id;
  m.child_frame_id = s.child_frame_id;
  m.x = s.T_odom_base.x;
  m.y = s.T_odom_base.y;
  m.yaw = s.T_odom_base.yaw;
  m.vx = s.vx_mps;
  m.vy = s.vy_mps;
  m.wz = s.wz_radps;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.covariance[i * 3 + j] = s.covariance(i, j);
  return m;
}

bool fromLcm(const laflector_lcm::odometry_t& msg, OdometrySample& out, std::string& error) {
  constexpr int64_t kMaxUtime = INT64_MAX / kNsPerUs;
  if (msg.utime > kMaxUtime || msg.utime < -kMaxUtime) {
    error = "utime " + std::to_string(msg.utime) + " is out of range";
    return false;
  }
  for (double v : {msg.x, msg.y, msg.yaw, msg.vx, msg.vy, msg.wz}) {
    if (!std::isfinite(v)) {
      error = "non-finite pose or velocity";
      return false;
    }
  }
  out = OdometrySample();
  out.stamp_ns = out.header_stamp_ns = utimeToNs(msg.utime);
  out.frame_id = msg.frame_id;
  out.child_frame_id = msg.child_frame_id;
  out.T_odom_base = geometry::Pose2(msg.x, msg.y, msg.yaw);
  out.vx_mps = msg.vx;
  out.vy_mps = msg.vy;
  out.wz_radps = msg.wz;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double c = msg.covariance[i * 3 + j];
      out.covariance(i, j) = std::isfinite(c) ? c : 0.0;
    }
  return true;
}

bool decodeOdometryT(const void* data, std::size_t size, laflector_lcm::odometry_t& msg, std::string& error) {
  if (size > static_cast<std::size_t>(INT32_MAX)) {
    error = "message too large";
    return false;
  }
  // Two strings bounded by the buffer: lcm-gen's decoder checks lengths itself.
  const int n = msg.decode(data, 0, static_cast<int>(size));
  if (n < 0) {
    error = "not a complete laflector_lcm.odometry_t";
    return false;
  }
  return true;
}

}  // namespace laflector::sensors
