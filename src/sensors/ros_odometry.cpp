/// @file nav_msgs/Odometry and tf2_msgs/TFMessage wire formats (ROS 1
/// serialization and ROS 2 CDR), planar part only.

#include <cmath>
#include <cstring>

#include "sensors/byte_io.h"
#include "sensors/odometry.h"
#include "sensors/ros_laser_scan.h"

namespace laflector::sensors {
namespace {

using detail::ByteReader;
using detail::ByteWriter;

/// Reads either wire format: ROS 1 (packed little-endian, header seq) or CDR
/// (no seq, each primitive aligned to its size counting from byte 4, strings
/// with a NUL, either byte order).
class WireReader {
 public:
  WireReader(const uint8_t* data, std::size_t size, bool cdr) : r_(data, size), cdr_(cdr) {}

  /// CDR: the 4-byte encapsulation header (00 01 little-endian, 00 00 big).
  bool encapsulation(std::string& error) {
    if (!cdr_) return true;
    const uint8_t* h = nullptr;
    if (!r_.readBytes(4, h)) {
      error = "CDR message is shorter than its encapsulation header";
      return false;
    }
    if (h[0] != 0 || (h[1] != 0 && h[1] != 1)) {
      error = "unknown CDR encapsulation " + std::to_string(h[0]) + " " + std::to_string(h[1]);
      return false;
    }
    swap_ = h[1] == 0;
    return true;
  }
  bool u32(uint32_t& v) {
    if (cdr_ && !r_.align(4, 4)) return false;
    if (!r_.read(v)) return false;
    if (swap_) v = __builtin_bswap32(v);
    return true;
  }
  bool f64(double& v) {
    if (cdr_ && !r_.align(8, 4)) return false;
    uint64_t u = 0;
    if (!r_.read(u)) return false;
    if (swap_) u = __builtin_bswap64(u);
    std::memcpy(&v, &u, 8);
    return true;
  }
  bool str(std::string& s) {
    uint32_t n = 0;
    if (!u32(n)) return false;
    const uint8_t* p = nullptr;
    if (!r_.readBytes(n, p)) return false;
    s.assign(reinterpret_cast<const char*>(p), n);
    if (cdr_ && !s.empty() && s.back() == '\0') s.pop_back();
    return true;
  }
  /// std_msgs/Header.
  bool header(int64_t& stamp_ns, std::string& frame) {
    uint32_t seq = 0, sec = 0, nsec = 0;
    if (!cdr_ && !u32(seq)) return false;
    if (!u32(sec) || !u32(nsec)) return false;
    stamp_ns = cdr_ ? rosTimeToNs(static_cast<int32_t>(sec), nsec) : rosTimeToNs(sec, nsec);
    return str(frame);
  }
  bool f64s(double* v, int n) {
    for (int i = 0; i < n; ++i)
      if (!f64(v[i])) return false;
    return true;
  }

 private:
  ByteReader r_;
  bool cdr_;
  bool swap_ = false;
};

std::string stripSlash(std::string s) {
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  return s;
}

bool allFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

bool decodeOdometry(WireReader& r, OdometrySample& out, std::string& error, const char* name) {
  if (!r.encapsulation(error)) return false;
  int64_t stamp = 0;
  std::string frame, child;
  if (!r.header(stamp, frame) || !r.str(child)) {
    error = std::string(name) + " header is cut short";
    return false;
  }
  double pose[7], pcov[36], twist[6], tcov[36];
  if (!r.f64s(pose, 7) || !r.f64s(pcov, 36) || !r.f64s(twist, 6) || !r.f64s(tcov, 36)) {
    error = std::string(name) + " is cut short in its pose/twist fields";
    return false;
  }
  if (!allFinite(pose, 7) || !allFinite(twist, 6)) {
    error = std::string(name) + " has a non-finite pose or twist";
    return false;
  }
  out = OdometrySample();
  out.header_stamp_ns = stamp;
  out.frame_id = stripSlash(frame);
  out.child_frame_id = stripSlash(child);
  out.T_odom_base = geometry::Pose2(pose[0], pose[1], yawOfQuaternion(pose[3], pose[4], pose[5], pose[6]));
  out.vx_mps = twist[0];
  out.vy_mps = twist[1];
  out.wz_radps = twist[5];
  // (x, y, yaw) of the 6x6 (x, y, z, roll, pitch, yaw) covariance.
  const int idx[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double c = pcov[idx[i] * 6 + idx[j]];
      out.covariance(i, j) = std::isfinite(c) ? c : 0.0;
    }
  return true;
}

bool decodeTf(WireReader& r, std::vector<FrameTransform>& out, std::string& error, const char* name) {
  out.clear();
  if (!r.encapsulation(error)) return false;
  uint32_t n = 0;
  if (!r.u32(n)) {
    error = std::string(name) + " is empty";
    return false;
  }
  for (uint32_t i = 0; i < n; ++i) {
    FrameTransform t;
    std::string frame, child;
    double v[7];
    if (!r.header(t.stamp_ns, frame) || !r.str(child) || !r.f64s(v, 7)) {
      error = std::string(name) + " is cut short in transform " + std::to_string(i) + " of " + std::to_string(n);
      return false;
    }
    if (!allFinite(v, 7)) {
      error = std::string(name) + " transform " + stripSlash(frame) + " -> " + stripSlash(child) + " is not finite";
      return false;
    }
    t.parent = stripSlash(frame);
    t.child = stripSlash(child);
    t.T_parent_child = geometry::Pose2(v[0], v[1], yawOfQuaternion(v[3], v[4], v[5], v[6]));
    out.push_back(std::move(t));
  }
  return true;
}

/// Writes either wire format (CDR little-endian).
class WireWriter {
 public:
  WireWriter(std::vector<uint8_t>& out, bool cdr) : out_(out), w_(out), cdr_(cdr) {
    if (cdr_) w_.writeBytes("\x00\x01\x00\x00", 4);
  }
  void align(std::size_t a) {
    if (!cdr_) return;
    while ((out_.size() - 4) % a != 0) out_.push_back(0);
  }
  void u32(uint32_t v) {
    align(4);
    w_.write(v);
  }
  void f64(double v) {
    align(8);
    w_.write(v);
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    w_.writeString(s);
    if (cdr_) out_.push_back(0);
  }
  void header(uint32_t seq, int64_t stamp_ns, const std::string& frame) {
    if (!cdr_) u32(seq);
    int64_t sec = stamp_ns / 1000000000LL, nsec = stamp_ns % 1000000000LL;
    if (nsec < 0) {
      nsec += 1000000000LL;
      --sec;
    }
    u32(static_cast<uint32_t>(sec));
    u32(static_cast<uint32_t>(nsec));
    str(frame);
  }
  /// Planar pose as position + quaternion about z.
  void pose(const geometry::Pose2& p) {
    for (double v : {p.x, p.y, 0.0, 0.0, 0.0, std::sin(p.yaw / 2), std::cos(p.yaw / 2)}) f64(v);
  }

 private:
  std::vector<uint8_t>& out_;
  ByteWriter w_;
  bool cdr_;
};

std::vector<uint8_t> encodeOdometry(const OdometrySample& s, uint32_t seq, bool cdr) {
  std::vector<uint8_t> out;
  WireWriter w(out, cdr);
  w.header(seq, s.header_stamp_ns != 0 ? s.header_stamp_ns : s.stamp_ns, s.frame_id);
  w.str(s.child_frame_id);
  w.pose(s.T_odom_base);
  const int idx[3] = {0, 1, 5};
  double cov[36] = {0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cov[idx[i] * 6 + idx[j]] = s.covariance(i, j);
  for (double c : cov) w.f64(c);
  for (double v : {s.vx_mps, s.vy_mps, 0.0, 0.0, 0.0, s.wz_radps}) w.f64(v);
  for (int i = 0; i < 36; ++i) w.f64(0.0);
  return out;
}

std::vector<uint8_t> encodeTf(const std::vector<FrameTransform>& tfs, bool cdr) {
  std::vector<uint8_t> out;
  WireWriter w(out, cdr);
  w.u32(static_cast<uint32_t>(tfs.size()));
  for (const auto& t : tfs) {
    w.header(0, t.stamp_ns, t.parent);
    w.str(t.child);
    w.pose(t.T_parent_child);
  }
  return out;
}

}  // namespace

double yawOfQuaternion(double qx, double qy, double qz, double qw) {
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (n > 0) {
    qx /= n;
    qy /= n;
    qz /= n;
    qw /= n;
  }
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

bool decodeRos1Odometry(const uint8_t* data, std::size_t size, OdometrySample& out, std::string& error) {
  WireReader r(data, size, false);
  return decodeOdometry(r, out, error, "Odometry");
}
bool decodeCdrOdometry(const uint8_t* data, std::size_t size, OdometrySample& out, std::string& error) {
  WireReader r(data, size, true);
  return decodeOdometry(r, out, error, "CDR Odometry");
}
bool decodeRos1Tf(const uint8_t* data, std::size_t size, std::vector<FrameTransform>& out, std::string& error) {
  WireReader r(data, size, false);
  return decodeTf(r, out, error, "TFMessage");
}
bool decodeCdrTf(const uint8_t* data, std::size_t size, std::vector<FrameTransform>& out, std::string& error) {
  WireReader r(data, size, true);
  return decodeTf(r, out, error, "CDR TFMessage");
}
std::vector<uint8_t> encodeRos1Odometry(const OdometrySample& s, uint32_t header_seq) {
  return encodeOdometry(s, header_seq, false);
}
std::vector<uint8_t> encodeCdrOdometry(const OdometrySample& s) { return encodeOdometry(s, 0, true); }
std::vector<uint8_t> encodeRos1Tf(const std::vector<FrameTransform>& tfs) { return encodeTf(tfs, false); }
std::vector<uint8_t> encodeCdrTf(const std::vector<FrameTransform>& tfs) { return encodeTf(tfs, true); }

}  // namespace laflector::sensors
