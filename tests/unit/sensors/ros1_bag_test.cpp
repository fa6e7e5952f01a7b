#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "common/error.h"
#include "recording_fixtures.h"
#include "sensors/ros1_bag_writer.h"
#include "sensors/scan_hygiene.h"
#include "sensors/scan_source.h"
#include "testing/test_util.h"

namespace laflector::sensors {
namespace {

using fixtures::makeScan;

/// Two topics interleaved (front at 10 Hz, back offset by 30 ms), `n` each.
std::string writeTwoTopicBag(const std::string& dir, const std::string& compression, int n = 50,
                             std::size_t chunk_bytes = 768 * 1024) {
  const std::string path = dir + "/two_" + compression + ".bag";
  Ros1BagWriterOptions opt;
  opt.compression = compression;
  opt.chunk_threshold_bytes = chunk_bytes;
  Ros1BagWriter w(path, opt);
  for (int k = 0; k < n; ++k) {
    const int64_t t = 1600000000000000000LL + k * 100000000LL;
    w.write("/front/scan", makeScan("front_scan", t, k), "front");
    w.write("back/scan", makeScan("back_scan", t + 30000000, 1000 + k), "back");
  }
  w.close();
  return path;
}

void expectSame(const Scan& a, const Scan& b) {
  EXPECT_EQ(a.header_stamp_ns, b.header_stamp_ns);
  EXPECT_EQ(a.record_stamp_ns, b.record_stamp_ns);
  EXPECT_TRUE(fixtures::sameFloat(a.angle_min_rad, b.angle_min_rad));
  EXPECT_TRUE(fixtures::sameFloat(a.angle_increment_rad, b.angle_increment_rad));
  EXPECT_TRUE(fixtures::sameFloat(a.range_min_m, b.range_min_m));
  EXPECT_TRUE(fixtures::sameFloat(a.range_max_m, b.range_max_m));
  EXPECT_TRUE(fixtures::sameFloat(a.scan_time_s, b.scan_time_s));
  ASSERT_EQ(a.ranges_m.size(), b.ranges_m.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(fixtures::sameFloat(a.ranges_m[i], b.ranges_m[i])) << i;
  EXPECT_EQ(a.intensities, b.intensities);
}

class Ros1BagTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Ros1BagTest, WriterThenReaderIsExactAndTimeOrdered) {
  const std::string dir = testing::makeTempDir("ros1bag");
  // Small chunks so several chunks (and their index records) are exercised.
  const std::string path = writeTwoTopicBag(dir, GetParam(), 50, 8 * 1024);
  EXPECT_EQ(detectFormat(path), RecordingFormat::kRos1Bag);
  auto src = openRecording(path);
  const auto topics = src->topics();
  ASSERT_EQ(topics.size(), 2u);
  for (const auto& t : topics) {
    EXPECT_EQ(t.type, "sensor_msgs/LaserScan");
    EXPECT_EQ(t.messages, 50);
  }
  const std::vector<Scan> scans = readAllScans(*src);
  ASSERT_EQ(scans.size(), 100u);
  EXPECT_EQ(src->skips().total(), 0);
  int nf = 0, nb = 0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const Scan& s = scans[i];
    if (i > 0) {
      EXPECT_LT(scans[i - 1].record_stamp_ns, s.record_stamp_ns);  // time order across topics
    }
    const bool front = s.topic == "/front/scan";
    const int k = front ? nf : nb;
    const int64_t t = 1600000000000000000LL + k * 100000000LL + (front ? 0 : 30000000);
    Scan want = makeScan(front ? "front_scan" : "back_scan", t, front ? k : 1000 + k);
    expectSame(s, want);
    EXPECT_EQ(s.stamp_ns, t);  // header clock by default
    EXPECT_EQ(s.sensor, front ? "front_scan" : "back_scan");
    EXPECT_EQ(s.seq, k);
    (front ? nf : nb)++;
  }
  EXPECT_EQ(nf, 50);
  EXPECT_EQ(nb, 50);
}

INSTANTIATE_TEST_SUITE_P(Compression, Ros1BagTest, ::testing::Values("none", "bz2", "lz4"));

TEST(Ros1Bag, RecordClockAndTopicFilter) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = writeTwoTopicBag(dir, "none", 10);
  SourceOptions opt;
  opt.clock = Clock::kRecordTime;
  opt.topics = {"back/scan"};
  auto src = openRecording(path, opt);
  const auto scans = readAllScans(*src);
  ASSERT_EQ(scans.size(), 10u);
  for (const auto& s : scans) {
    EXPECT_EQ(s.topic, "back/scan");
    EXPECT_EQ(s.stamp_ns, s.record_stamp_ns);
    EXPECT_EQ(s.record_stamp_ns - s.header_stamp_ns, 1000000);
  }
  opt.topics = {"/back/scan", "front/scan"};  // leading slash optional both ways
  EXPECT_EQ(readAllScans(path, opt).size(), 20u);
}

TEST(Ros1Bag, UnknownTopicNamesItAndListsTheOthers) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = writeTwoTopicBag(dir, "none", 3);
  SourceOptions opt;
  opt.topics = {"/nope"};
  try {
    openRecording(path, opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'/nope'"), std::string::npos) << m;
    EXPECT_NE(m.find("/front/scan"), std::string::npos) << m;
    EXPECT_NE(m.find("back/scan"), std::string::npos) << m;
    EXPECT_NE(m.find(path), std::string::npos) << m;
  }
}

TEST(Ros1Bag, NegativeIncrementKeepsFirstBeamAngle) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = dir + "/neg.bag";
  Scan s = makeScan("x", 1000000000, 0, 541, false);
  s.angle_min_rad = static_cast<float>(135.0 * M_PI / 180.0);
  s.angle_increment_rad = static_cast<float>(-0.5 * M_PI / 180.0);
  {
    Ros1BagWriter w(path);
    w.write("front_laser_link", s, "front_laser_link");
  }
  auto src = openRecording(path);
  Scan r;
  ASSERT_TRUE(src->next(r));
  EXPECT_EQ(r.sensor, "front_laser_link");
  EXPECT_NEAR(r.angle(0) * 180.0 / M_PI, 135.0, 1e-5);
  EXPECT_NEAR(r.angle(540) * 180.0 / M_PI, -135.0, 1e-3);
}

TEST(Ros1Bag, TruncatedAtManyOffsetsDeliversTheScansBeforeTheCut) {
  const std::string dir = testing::makeTempDir("ros1bag");
  for (const std::string comp : {"none", "bz2", "lz4"}) {
    const std::string path = writeTwoTopicBag(dir, comp, 40, 4 * 1024);
    const std::vector<uint8_t> bytes = fixtures::readBytes(path);
    const std::size_t full = readAllScans(path).size();
    ASSERT_EQ(full, 80u);
    std::size_t last = 0;
    const std::string cut = dir + "/cut_" + comp + ".bag";
    for (std::size_t n : {bytes.size() - 1, bytes.size() - 200, bytes.size() * 3 / 4, bytes.size() / 2,
                          bytes.size() / 5, std::size_t{4200}, std::size_t{5000}}) {
      if (n <= 13 + 4096 || n >= bytes.size()) continue;  // inside the bag header: tested below
      fixtures::writeBytes(cut, bytes, n);
      SourceOptions opt;
      opt.quiet = true;
      auto src = openRecording(cut, opt);
      const auto scans = readAllScans(*src);
      EXPECT_GE(src->skips().total(), 1) << comp << " cut at " << n;
      EXPECT_EQ(src->skips().count(skip_reason::kTruncated), 1) << comp << " cut at " << n;
      // Scans are a prefix in time of the full recording (nothing invented).
      for (std::size_t i = 1; i < scans.size(); ++i) {
        EXPECT_LT(scans[i - 1].record_stamp_ns, scans[i].record_stamp_ns);
      }
      if (n == bytes.size() - 1) {
        EXPECT_EQ(scans.size(), full) << comp;  // only the index is damaged
      }
      if (n == bytes.size() / 2 && comp == "none") {
        // Uncompressed chunks are salvaged up to the cut record.
        EXPECT_GE(scans.size(), full * 2 / 5) << comp;
      }
      if (n == bytes.size() / 2) {
        EXPECT_GE(scans.size(), full / 4) << comp;
      }
      last = scans.size();
    }
    (void)last;
    // Cut inside the 4096-byte bag header: a clear error naming the file.
    fixtures::writeBytes(cut, bytes, 100);
    try {
      openRecording(cut);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
    }
  }
}

TEST(Ros1Bag, TruncationSkipNamesTheFile) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = writeTwoTopicBag(dir, "none", 20);
  const std::vector<uint8_t> bytes = fixtures::readBytes(path);
  const std::string cut = dir + "/cut.bag";
  fixtures::writeBytes(cut, bytes, bytes.size() / 2);
  ::testing::internal::CaptureStderr();
  auto src = openRecording(cut);
  const std::size_t n = readAllScans(*src).size();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_GT(n, 10u);
  EXPECT_LT(n, 40u);
  EXPECT_NE(err.find(cut), std::string::npos) << err;
  EXPECT_NE(err.find("ends inside"), std::string::npos) << err;
}

/// Offset of the n-th message data record header ("op=\x02") in the file.
std::size_t findNthMessageRecord(const std::vector<uint8_t>& b, int nth) {
  const char pat[] = {'o', 'p', '=', 2};
  int seen = 0;
  for (std::size_t i = 0; i + 4 <= b.size(); ++i) {
    if (std::memcmp(&b[i], pat, 4) == 0 && seen++ == nth) return i;
  }
  return 0;
}

TEST(Ros1Bag, CorruptBytesInAChunkAreCountedSkips) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = writeTwoTopicBag(dir, "none", 20);
  std::vector<uint8_t> bytes = fixtures::readBytes(path);
  // Break the op field of the 5th message record and the array length of the 9th.
  const std::size_t a = findNthMessageRecord(bytes, 4);
  ASSERT_GT(a, 0u);
  bytes[a + 3] = 9;
  const std::size_t b = findNthMessageRecord(bytes, 8);
  ASSERT_GT(b, 0u);
  // Record: ... op=2 | conn field | time field | data_len | LaserScan: seq stamp frame_id ...
  // Put a huge frame_id length into the LaserScan header.
  uint32_t hdr_len = 0;
  const std::size_t rec = b - 4 - 4;  // "op=" is the first field: its length, then header_len
  std::memcpy(&hdr_len, &bytes[rec], 4);
  const std::size_t msg = rec + 4 + hdr_len + 4;
  const uint32_t huge = 0x7fffffff;
  std::memcpy(&bytes[msg + 12], &huge, 4);
  const std::string bad = dir + "/corrupt.bag";
  fixtures::writeBytes(bad, bytes);
  SourceOptions opt;
  opt.quiet = true;
  auto src = openRecording(bad, opt);
  EXPECT_EQ(readAllScans(*src).size(), 38u);
  EXPECT_EQ(src->skips().count(skip_reason::kCorruptChunk), 1);  // index points at a non-message
  EXPECT_EQ(src->skips().count(skip_reason::kMalformed), 1);     // frame_id runs past the message
  EXPECT_EQ(src->skipsByTopic().at("/front/scan") + src->skipsByTopic().at("back/scan"), 2);
}

TEST(Ros1Bag, CorruptCompressedChunkLosesOnlyThatChunk) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string path = writeTwoTopicBag(dir, "bz2", 40, 4 * 1024);
  std::vector<uint8_t> bytes = fixtures::readBytes(path);
  // The first chunk's bz2 stream starts after the chunk record header ("BZh").
  std::size_t z = 0;
  for (std::size_t i = 4109; i + 3 < bytes.size(); ++i) {
    if (bytes[i] == 'B' && bytes[i + 1] == 'Z' && bytes[i + 2] == 'h') {
      z = i;
      break;
    }
  }
  ASSERT_GT(z, 0u);
  for (std::size_t i = z + 40; i < z + 60; ++i) bytes[i] ^= 0x5a;
  const std::string bad = dir + "/corrupt_bz2.bag";
  fixtures::writeBytes(bad, bytes);
  SourceOptions opt;
  opt.quiet = true;
  auto src = openRecording(bad, opt);
  const std::size_t n = readAllScans(*src).size();
  EXPECT_LT(n, 80u);
  EXPECT_GT(n, 40u);
  EXPECT_EQ(static_cast<int64_t>(n) + src->skips().count(skip_reason::kCorruptChunk) - 1, 80);
}

TEST(Ros1Bag, NotABagIsAClearError) {
  const std::string dir = testing::makeTempDir("ros1bag");
  const std::string p = dir + "/x.bag";
  fixtures::writeBytes(p, {'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '1', '.', '2', '\n'});
  try {
    openRecording(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  EXPECT_THROW(openRecording(dir + "/missing.bag"), InputError);
}

}  // namespace
}  // namespace laflector::sensors

namespace laflector::sensors {
namespace {

// The bag 2.0 files we write must open in real rosbag tooling: the
// independent Python `rosbags` reader checks the index, chunk info and
// connection records. Skipped where `pip install rosbags` was not done.
TEST(Ros1BagWriter, IndependentRosbagsReaderReadsOurBags) {
  if (testing::runCommand("python3 -c 'import rosbags' 2>/dev/null").exit_code != 0) {
    GTEST_SKIP() << "python3 rosbags not installed";
  }
  const std::string dir = testing::makeTempDir("ros1bag");
  for (const std::string comp : {"none", "bz2", "lz4"}) {
    const std::string path = writeTwoTopicBag(dir, comp, 30, 4 * 1024);
    const auto r = testing::runCommand("python3 " + testing::sourceDir() +
                                       "/tests/tools/check_bag_with_rosbags.py " + path);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("/front/scan 30 1600000000000000000 1600000002900000000 1.0 20"), std::string::npos)
        << comp << ": " << r.output;
    EXPECT_NE(r.output.find("back/scan 30 1600000000030000000 1600000002930000000 501.0 20"), std::string::npos)
        << comp << ": " << r.output;
  }
}

}  // namespace
}  // namespace laflector::sensors
