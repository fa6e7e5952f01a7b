#include "sensors/ros1_bag_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include "common/error.h"
#include "sensors/byte_io.h"
#include "sensors/ros1_bag.h"
#include "sensors/ros_laser_scan.h"

namespace laflector::sensors {
namespace {

using detail::ByteWriter;

// sensor_msgs/LaserScan as rosbag stores it in connection records (the
// message definition with its dependencies, separated by '=' lines).
constexpr const char* kLaserScanDefinition =
    "Header header\n"
    "float32 angle_min\n"
    "float32 angle_max\n"
    "float32 angle_increment\n"
    "float32 time_increment\n"
    "float32 scan_time\n"
    "float32 range_min\n"
    "float32 range_max\n"
    "float32[] ranges\n"
    "float32[] intensities\n"
    "\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n";

constexpr const char* kHeaderDefinition =
    "================================================================================\n"
    "MSG: std_msgs/Header\n"
    "uint32 seq\n"
    "time stamp\n"
    "string frame_id\n";
constexpr const char* kPoseDefinitions =
    "================================================================================\n"
    "MSG: geometry_msgs/Point\n"
    "float64 x\nfloat64 y\nfloat64 z\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Quaternion\n"
    "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Vector3\n"
    "float64 x\nfloat64 y\nfloat64 z\n";
const std::string kOdometryDefinition = std::string(
    "Header header\n"
    "string child_frame_id\n"
    "geometry_msgs/PoseWithCovariance pose\n"
    "geometry_msgs/TwistWithCovariance twist\n") + kHeaderDefinition +
    "================================================================================\n"
    "MSG: geometry_msgs/PoseWithCovariance\n"
    "geometry_msgs/Pose pose\n"
    "float64[36] covariance\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Pose\n"
    "geometry_msgs/Point position\n"
    "geometry_msgs/Quaternion orientation\n" + kPoseDefinitions +
    "================================================================================\n"
    "MSG: geometry_msgs/TwistWithCovariance\n"
    "geometry_msgs/Twist twist\n"
    "float64[36] covariance\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Twist\n"
    "geometry_msgs/Vector3 linear\n"
    "geometry_msgs/Vector3 angular\n";
const std::string kTfDefinition = std::string(
    "geometry_msgs/TransformStamped[] transforms\n"
    "================================================================================\n"
    "MSG: geometry_msgs/TransformStamped\n"
    "Header header\n"
    "string child_frame_id\n"
    "geometry_msgs/Transform transform\n") + kHeaderDefinition +
    "================================================================================\n"
    "MSG: geometry_msgs/Transform\n"
    "geometry_msgs/Vector3 translation\n"
    "geometry_msgs/Quaternion rotation\n" + kPoseDefinitions;
constexpr const char* kOdometryMd5 = "cd5e73d190d741a2f92e81eda573aca7";
constexpr const char* kTfMd5 = "94810edda583a504dfda3829e70d7eec";

struct RosTime {
  uint32_t sec = 0, nsec = 0;
  int64_t ns() const { return static_cast<int64_t>(sec) * 1000000000LL + nsec; }
};

RosTime toRosTime(int64_t ns) {
  if (ns < 0) ns = 0;
  return {static_cast<uint32_t>(ns / 1000000000LL), static_cast<uint32_t>(ns % 1000000000LL)};
}

/// A record header field list being built.
class Header {
 public:
  template <typename T>
  Header& add(const std::string& name, const T& v) {
    return addBytes(name, &v, sizeof(T));
  }
  Header& add(const std::string& name, const std::string& v) { return addBytes(name, v.data(), v.size()); }
  Header& add(const std::string& name, RosTime t) {
    uint8_t b[8];
    std::memcpy(b, &t.sec, 4);
    std::memcpy(b + 4, &t.nsec, 4);
    return addBytes(name, b, 8);
  }
  Header& op(uint8_t code) { return addBytes("op", &code, 1); }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  Header& addBytes(const std::string& name, const void* p, std::size_t n) {
    ByteWriter w(bytes_);
    w.write(static_cast<uint32_t>(name.size() + 1 + n));
    w.writeString(name);
    bytes_.push_back('=');
    w.writeBytes(p, n);
    return *this;
  }
  std::vector<uint8_t> bytes_;
};

void appendRecord(std::vector<uint8_t>& out, const Header& h, const void* data, std::size_t n) {
  ByteWriter w(out);
  w.write(static_cast<uint32_t>(h.bytes().size()));
  w.writeBytes(h.bytes().data(), h.bytes().size());
  w.write(static_cast<uint32_t>(n));
  w.writeBytes(data, n);
}

struct ConnectionInfo {
  uint32_t id = 0;
  std::string topic;
  std::vector<uint8_t> header;  ///< connection header (the record's data)
};

struct IndexEntry {
  RosTime time;
  uint32_t offset = 0;
};

struct ChunkInfo {
  uint64_t pos = 0;
  RosTime start, end;
  std::map<uint32_t, uint32_t> counts;
};

}  // namespace

struct Ros1BagWriter::Impl {
  std::string path;
  Ros1BagWriterOptions options;
  FILE* f = nullptr;
  bool closed = false;
  std::map<std::string, ConnectionInfo> connections;  // by topic
  std::vector<ChunkInfo> chunk_infos;
  // The open chunk.
  std::vector<uint8_t> chunk;
  std::map<uint32_t, std::vector<IndexEntry>> chunk_index;
  RosTime chunk_start, chunk_end;
  bool chunk_empty = true;
  std::map<std::string, uint32_t> header_seq;

  void put(const std::vector<uint8_t>& b) {
    if (!b.empty() && std::fwrite(b.data(), 1, b.size(), f) != b.size()) {
      throw Error(path + ": write failed (" + std::strerror(errno) + ")");
    }
  }
  uint64_t tell() const { return static_cast<uint64_t>(std::ftell(f)); }

  void writeBagHeader(uint64_t index_pos) {
    Header h;
    h.op(0x03).add("index_pos", index_pos)
        .add("conn_count", static_cast<uint32_t>(connections.size()))
        .add("chunk_count", static_cast<uint32_t>(chunk_infos.size()));
    // The bag header record is padded with spaces to 4096 bytes so it can be
    // rewritten in place on close.
    const std::size_t pad = 4096 - 4 - h.bytes().size() - 4;
    std::vector<uint8_t> rec;
    appendRecord(rec, h, std::string(pad, ' ').data(), pad);
    put(rec);
  }

  void flushChunk() {
    if (chunk_empty) return;
    ChunkInfo info;
    info.pos = tell();
    info.start = chunk_start;
    info.end = chunk_end;
    std::vector<uint8_t> out;
    Header h;
    h.op(0x05).add("compression", options.compression).add("size", static_cast<uint32_t>(chunk.size()));
    if (options.compression == "none") {
      appendRecord(out, h, chunk.data(), chunk.size());
    } else {
      const std::vector<uint8_t> z = ros1::compressChunk(options.compression, chunk);
      appendRecord(out, h, z.data(), z.size());
    }
    for (const auto& [conn, entries] : chunk_index) {
      Header ih;
      ih.op(0x04).add("ver", static_cast<uint32_t>(1)).add("conn", conn)
          .add("count", static_cast<uint32_t>(entries.size()));
      std::vector<uint8_t> data;
      ByteWriter w(data);
      for (const auto& e : entries) {
        w.write(e.time.sec);
        w.write(e.time.nsec);
        w.write(e.offset);
      }
      appendRecord(out, ih, data.data(), data.size());
      info.counts[conn] = static_cast<uint32_t>(entries.size());
    }
    put(out);
    chunk_infos.push_back(info);
    chunk.clear();
    chunk_index.clear();
    chunk_empty = true;
  }
};

Ros1BagWriter::Ros1BagWriter(const std::string& path, const Ros1BagWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->options = options;
  if (options.compression != "none" && options.compression != "bz2" && options.compression != "lz4") {
    throw Error(path + ": unsupported chunk compression '" + options.compression + "'");
  }
  impl_->f = std::fopen(path.c_str(), "wb");
  if (!impl_->f) throw Error(path + ": cannot create (" + std::strerror(errno) + ")");
  impl_->put(std::vector<uint8_t>(std::begin("#ROSBAG V2.0\n"), std::end("#ROSBAG V2.0\n") - 1));
  impl_->writeBagHeader(0);  // index_pos filled in by close()
}

Ros1BagWriter::~Ros1BagWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() explicitly to see the error.
  }
}

void Ros1BagWriter::write(const std::string& topic, const Scan& scan, const std::string& frame_id) {
  if (impl_->closed) throw Error(impl_->path + ": write after close");
  const std::vector<uint8_t> msg = encodeRos1LaserScan(scan, frame_id, impl_->header_seq[topic]++);
  writeMessage(topic, kRos1LaserScanType, kRos1LaserScanMd5, kLaserScanDefinition,
               scan.record_stamp_ns != 0 ? scan.record_stamp_ns : scan.stamp_ns, msg);
}

void Ros1BagWriter::writeOdometry(const std::string& topic, const OdometrySample& odom) {
  const auto seq = impl_->header_seq[topic]++;
  writeMessage(topic, kRos1OdometryType, kOdometryMd5, kOdometryDefinition,
               odom.record_stamp_ns != 0 ? odom.record_stamp_ns : odom.stamp_ns, encodeRos1Odometry(odom, seq));
}

void Ros1BagWriter::writeTf(const std::string& topic, const std::vector<FrameTransform>& tfs, int64_t record_ns) {
  const bool latched = topic == "/tf_static" || topic == "tf_static";
  writeMessage(topic, kRos1TfType, kTfMd5, kTfDefinition, record_ns, encodeRos1Tf(tfs), latched);
}

void Ros1BagWriter::writeMessage(const std::string& topic, const std::string& type, const std::string& md5,
                                 const std::string& definition, int64_t record_stamp_ns,
                                 const std::vector<uint8_t>& msg, bool latching) {
  Impl& m = *impl_;
  if (m.closed) throw Error(m.path + ": write after close");
  auto it = m.connections.find(topic);
  bool new_conn = false;
  if (it == m.connections.end()) {
    ConnectionInfo c;
    c.id = static_cast<uint32_t>(m.connections.size());
    c.topic = topic;
    Header ch;  // connection header: same field encoding as a record header
    ch.add("topic", topic).add("type", type).add("md5sum", md5).add("message_definition", definition);
    if (latching) ch.add("latching", std::string("1"));
    c.header = ch.bytes();
    it = m.connections.emplace(topic, std::move(c)).first;
    new_conn = true;
  }
  const ConnectionInfo& conn = it->second;
  const RosTime t = toRosTime(record_stamp_ns);
  if (m.chunk_empty) {
    m.chunk_start = m.chunk_end = t;
    m.chunk_empty = false;
  }
  if (t.ns() < m.chunk_start.ns()) m.chunk_start = t;
  if (t.ns() > m.chunk_end.ns()) m.chunk_end = t;
  if (new_conn) {
    // rosbag also writes a connection record into the chunk where the
    // connection first appears, so a cut bag still names its topics.
    Header h;
    h.op(0x07).add("conn", conn.id).add("topic", topic);
    appendRecord(m.chunk, h, conn.header.data(), conn.header.size());
  }
  const uint32_t offset = static_cast<uint32_t>(m.chunk.size());
  Header h;
  h.op(0x02).add("conn", conn.id).add("time", t);
  appendRecord(m.chunk, h, msg.data(), msg.size());
  m.chunk_index[conn.id].push_back({t, offset});
  if (m.chunk.size() >= m.options.chunk_threshold_bytes) m.flushChunk();
}

void Ros1BagWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.flushChunk();
  const uint64_t index_pos = m.tell();
  std::vector<uint8_t> out;
  std::vector<const ConnectionInfo*> by_id(m.connections.size());
  for (const auto& [topic, c] : m.connections) by_id[c.id] = &c;
  for (const ConnectionInfo* c : by_id) {
    Header h;
    h.op(0x07).add("conn", c->id).add("topic", c->topic);
    appendRecord(out, h, c->header.data(), c->header.size());
  }
  for (const ChunkInfo& ci : m.chunk_infos) {
    Header h;
    h.op(0x06).add("ver", static_cast<uint32_t>(1)).add("chunk_pos", ci.pos)
        .add("start_time", ci.start).add("end_time", ci.end)
        .add("count", static_cast<uint32_t>(ci.counts.size()));
    std::vector<uint8_t> data;
    ByteWriter w(data);
    for (const auto& [conn, n] : ci.counts) {
      w.write(conn);
      w.write(n);
    }
    appendRecord(out, h, data.data(), data.size());
  }
  m.put(out);
  std::fseek(m.f, 13, SEEK_SET);
  m.writeBagHeader(index_pos);
  const bool ok = std::fflush(m.f) == 0;
  std::fclose(m.f);
  m.f = nullptr;
  if (!ok) throw Error(m.path + ": write failed");
}

}  // namespace laflector::sensors
