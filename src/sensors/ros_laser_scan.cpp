#include "sensors/ros_laser_scan.h"

#include <cstring>

#include "sensors/byte_io.h"

namespace laflector::sensors {
namespace {

using detail::ByteReader;
using detail::ByteWriter;

int64_t headerStampOf(const Scan& s) { return s.header_stamp_ns != 0 ? s.header_stamp_ns : s.stamp_ns; }

float angleMaxOf(const Scan& s) {
  return s.size() > 0 ? static_cast<float>(s.angle(s.size() - 1)) : s.angle_min_rad;
}

/// Reads `count` floats (4-byte, little-endian or swapped) into `out`.
bool readFloats(ByteReader& r, uint32_t count, bool swap, std::vector<float>& out) {
  if (r.remaining() / 4 < count) return false;
  const uint8_t* p = nullptr;
  r.readBytes(static_cast<std::size_t>(count) * 4, p);
  out.resize(count);
  if (count > 0) std::memcpy(out.data(), p, static_cast<std::size_t>(count) * 4);
  if (swap) {
    for (auto& f : out) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      u = __builtin_bswap32(u);
      std::memcpy(&f, &u, 4);
    }
  }
  return true;
}

/// What sets the two LaserScan wire formats apart (the fields and their
/// order are the same). CDR, unlike ROS 1: no seq in the header, 4-byte fields
/// aligned counting from byte 4, a NUL-terminated frame_id, signed seconds,
/// up to 7 bytes of padding at the end, either byte order.
struct Wire {
  bool cdr = false;
  bool swap = false;  ///< big-endian CDR
  /// Starts every error message.
  const char* name() const { return cdr ? "CDR LaserScan" : "LaserScan"; }
  /// What the format calls an array.
  const char* arrayWord() const { return cdr ? "sequence" : "array"; }
};

/// Decodes the message that `r` holds from its header on (for CDR: after the
/// 4-byte encapsulation header).
bool decodeLaserScan(ByteReader& r, const Wire& w, Scan& out, LaserScanExtras& extras, std::string& error) {
  const std::string name = w.name();
  auto u32 = [&](uint32_t& v) {
    if (w.cdr && !r.align(4, 4)) return false;
    if (!r.read(v)) return false;
    if (w.swap) v = __builtin_bswap32(v);
    return true;
  };
  uint32_t seq = 0, sec = 0, nsec = 0, frame_len = 0;
  if ((!w.cdr && !u32(seq)) || !u32(sec) || !u32(nsec) || !u32(frame_len)) {
    error = name + " header is cut short (" + std::to_string(r.size()) + " bytes)";
    return false;
  }
  const uint8_t* frame = nullptr;
  if (!r.readBytes(frame_len, frame)) {
    error = name + " frame_id length " + std::to_string(frame_len) + " runs past the message";
    return false;
  }
  float f[7];
  for (float& v : f) {
    uint32_t u = 0;
    if (!u32(u)) {
      error = name + " is cut short in its angle/range fields";
      return false;
    }
    std::memcpy(&v, &u, 4);
  }
  uint32_t n = 0;
  if (!u32(n) || !readFloats(r, n, w.swap, out.ranges_m)) {
    error = name + " ranges " + w.arrayWord() + " (" + std::to_string(n) + " values) runs past the message";
    return false;
  }
  uint32_t ni = 0;
  if (!u32(ni) || !readFloats(r, ni, w.swap, out.intensities)) {
    error = name + " intensities " + w.arrayWord() + " (" + std::to_string(ni) + " values) runs past the message";
    return false;
  }
  // CDR serializers may pad the end to 4 or 8 bytes; more than that is not a LaserScan.
  if (r.remaining() > (w.cdr ? 7u : 0u)) {
    error = name + " has " + std::to_string(r.remaining()) + " trailing bytes";
    return false;
  }
  // A CDR string length counts its NUL terminator.
  std::size_t flen = frame_len;
  if (w.cdr && flen > 0 && frame[flen - 1] == 0) --flen;
  extras.header_seq = seq;
  extras.frame_id.assign(reinterpret_cast<const char*>(frame), flen);
  out.header_stamp_ns = rosTimeToNs(w.cdr ? int64_t{static_cast<int32_t>(sec)} : int64_t{sec}, nsec);
  out.angle_min_rad = f[0];
  extras.angle_max_rad = f[1];
  out.angle_increment_rad = f[2];
  extras.time_increment_s = f[3];
  out.scan_time_s = f[4];
  out.range_min_m = f[5];
  out.range_max_m = f[6];
  return true;
}

/// Writes the fields after frame_id (both formats: 4-byte aligned there).
void encodeLaserScanFields(ByteWriter& w, const Scan& s) {
  w.write(s.angle_min_rad);
  w.write(angleMaxOf(s));
  w.write(s.angle_increment_rad);
  w.write(0.0f);  // time_increment: unknown
  w.write(s.scan_time_s);
  w.write(s.range_min_m);
  w.write(s.range_max_m);
  w.write(static_cast<uint32_t>(s.ranges_m.size()));
  w.writeBytes(s.ranges_m.data(), 4 * s.ranges_m.size());
  w.write(static_cast<uint32_t>(s.intensities.size()));
  w.writeBytes(s.intensities.data(), 4 * s.intensities.size());
}

}  // namespace

bool decodeRos1LaserScan(const uint8_t* data, std::size_t size, Scan& out, LaserScanExtras& extras,
                         std::string& error) {
  ByteReader r(data, size);
  return decodeLaserScan(r, Wire{}, out, extras, error);
}

std::vector<uint8_t> encodeRos1LaserScan(const Scan& s, const std::string& frame_id, uint32_t header_seq) {
  std::vector<uint8_t> buf;
  buf.reserve(64 + frame_id.size() + 4 * (s.ranges_m.size() + s.intensities.size()));
  ByteWriter w(buf);
  const int64_t stamp = headerStampOf(s);
  w.write(header_seq);
  w.write(static_cast<uint32_t>(stamp / 1000000000LL));
  w.write(static_cast<uint32_t>(stamp % 1000000000LL));
  w.write(static_cast<uint32_t>(frame_id.size()));
  w.writeString(frame_id);
  encodeLaserScanFields(w, s);
  return buf;
}

bool decodeCdrLaserScan(const uint8_t* data, std::size_t size, Scan& out, LaserScanExtras& extras,
                        std::string& error) {
  ByteReader r(data, size);
  uint8_t encap[4];
  for (auto& b : encap) {
    if (!r.read(b)) {
      error = "CDR message shorter than its 4-byte encapsulation header";
      return false;
    }
  }
  if (encap[0] != 0 || encap[1] > 1) {
    error = "unsupported CDR encapsulation " + std::to_string(encap[0]) + " " + std::to_string(encap[1]);
    return false;
  }
  // 0 = CDR big-endian, 1 = little-endian.
  return decodeLaserScan(r, Wire{true, encap[1] == 0}, out, extras, error);
}

std::vector<uint8_t> encodeCdrLaserScan(const Scan& s, const std::string& frame_id) {
  std::vector<uint8_t> buf = {0, 1, 0, 0};
  ByteWriter w(buf);
  const int64_t stamp = headerStampOf(s);
  int64_t sec = stamp / 1000000000LL, nsec = stamp % 1000000000LL;
  if (nsec < 0) {
    nsec += 1000000000LL;
    --sec;
  }
  w.write(static_cast<int32_t>(sec));
  w.write(static_cast<uint32_t>(nsec));
  w.write(static_cast<uint32_t>(frame_id.size() + 1));
  w.writeString(frame_id);
  buf.push_back(0);
  while ((buf.size() - 4) % 4 != 0) buf.push_back(0);  // align the floats
  encodeLaserScanFields(w, s);
  return buf;
}

}  // namespace laflector::sensors
