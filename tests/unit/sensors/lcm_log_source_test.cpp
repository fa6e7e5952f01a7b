#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/time.h"
#include "recording_fixtures.h"
#include "sensors/lcm_scan_codec.h"
#include "sensors/scan_hygiene.h"
#include "sensors/scan_source.h"
#include "testing/test_util.h"

namespace laflector::sensors {
namespace {

using fixtures::makeScan;

std::vector<uint8_t> encode(const laflector_lcm::scan_t& m) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

void put(lcm::LogFile& log, const std::string& channel, int64_t utime, const std::vector<uint8_t>& data) {
  lcm::LogEvent ev{};
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(data.size());
  ev.data = const_cast<uint8_t*>(data.data());
  ASSERT_EQ(log.writeEvent(&ev), 0);
}

Scan scanAt(const std::string& sensor, int64_t utime, int k) {
  Scan s = makeScan(sensor, utimeToNs(utime), k);
  s.seq = k;
  return s;
}

TEST(LcmLogSource, ReadsScanChannelsExactlyInFileOrder) {
  const std::string dir = testing::makeTempDir("lcmlog");
  const std::string path = dir + "/a.lcmlog";
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    for (int k = 0; k < 10; ++k) {
      put(log, "SCAN_a", 1000000 + k * 100000 + 7, encode(toLcm(scanAt("a", 1000000 + k * 100000, k))));
      put(log, "SCAN_b", 1000000 + k * 100000 + 50007, encode(toLcm(scanAt("b", 1000000 + k * 100000 + 50000, k))));
      put(log, "OTHER", 1000000 + k * 100000 + 60000, {1, 2, 3});
    }
  }
  EXPECT_EQ(detectFormat(path), RecordingFormat::kLcmLog);
  auto src = openRecording(path);
  ASSERT_EQ(src->topics().size(), 2u);
  EXPECT_EQ(src->topics()[0].topic, "SCAN_a");
  EXPECT_EQ(src->topics()[0].messages, 10);
  const auto scans = readAllScans(*src);
  ASSERT_EQ(scans.size(), 20u);
  EXPECT_EQ(src->skips().total(), 0);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const int k = static_cast<int>(i / 2);
    const bool a = i % 2 == 0;
    const Scan want = scanAt(a ? "a" : "b", 1000000 + k * 100000 + (a ? 0 : 50000), k);
    EXPECT_EQ(scans[i].sensor, want.sensor);
    EXPECT_EQ(scans[i].topic, a ? "SCAN_a" : "SCAN_b");
    EXPECT_EQ(scans[i].stamp_ns, want.stamp_ns);
    EXPECT_EQ(scans[i].record_stamp_ns, want.stamp_ns + 7000);
    EXPECT_EQ(scans[i].seq, k);
    EXPECT_EQ(scans[i].ranges_m, want.ranges_m);
    EXPECT_EQ(scans[i].intensities, want.intensities);
    EXPECT_EQ(scans[i].angle_increment_rad, want.angle_increment_rad);
  }
  SourceOptions opt;
  opt.clock = Clock::kRecordTime;
  opt.topics = {"SCAN_b"};
  const auto b = readAllScans(path, opt);
  ASSERT_EQ(b.size(), 10u);
  EXPECT_EQ(b[0].stamp_ns, utimeToNs(1050007));
  opt.topics = {"SCAN_c"};
  try {
    openRecording(path, opt);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'SCAN_c'"), std::string::npos) << m;
    EXPECT_NE(m.find("SCAN_a, SCAN_b"), std::string::npos) << m;
  }
}

TEST(LcmLogSource, MalformedEventsAreCountedSkipsNamingChannelAndEvent) {
  const std::string dir = testing::makeTempDir("lcmlog");
  const std::string path = dir + "/bad.lcmlog";
  {
    lcm::LogFile log(path, "w");
    int64_t t = 1000000;
    auto good = [&](int k) { put(log, "SCAN_a", t, encode(toLcm(scanAt("a", t, k)))); t += 100000; };
    good(0);                                     // event 0
    put(log, "SCAN_a", t, {1, 2, 3, 4, 5});      // event 1: not a scan_t
    std::vector<uint8_t> cut = encode(toLcm(scanAt("a", t, 1)));
    cut.resize(cut.size() - 9);
    put(log, "SCAN_a", t, cut);                  // event 2: cut short
    laflector_lcm::scan_t mm = toLcm(scanAt("a", t, 2));
    mm.nintensities = 3;
    mm.intensities.resize(3);
    put(log, "SCAN_a", t, encode(mm));           // event 3: 20 ranges, 3 intensities
    std::vector<uint8_t> huge = encode(toLcm(scanAt("a", t, 3)));
    // nranges sits after fingerprint, utime, seq, sensor ("a\0": 4 + 2 bytes), 5 floats.
    const std::size_t at = 8 + 8 + 8 + 4 + 2 + 20;
    huge[at] = 0x7f;                             // event 4: nranges ~ 2^31
    put(log, "SCAN_a", t, huge);
    good(4);                                     // event 5
    Scan nan = scanAt("a", t, 5);
    nan.ranges_m = {std::nanf(""), std::numeric_limits<float>::infinity(), 0.0f, -1.0f, 25.0f, 0.01f, 3.0f};
    nan.intensities.clear();
    put(log, "SCAN_a", t, encode(toLcm(nan)));   // event 6: kept, beams classified
    t += 100000;
    Scan dup = scanAt("a", t - 100000, 6);
    put(log, "SCAN_a", t, encode(toLcm(dup)));   // event 7: duplicated stamp
    Scan old = scanAt("a", t - 500000, 7);
    put(log, "SCAN_a", t, encode(toLcm(old)));   // event 8: out of order
    Scan zero = scanAt("a", t, 8);
    zero.angle_increment_rad = 0.0f;
    put(log, "SCAN_a", t, encode(toLcm(zero)));  // event 9: invalid scan
    good(9);                                     // event 10
  }
  ::testing::internal::CaptureStderr();
  auto src = openRecording(path);
  const auto scans = readAllScans(*src);
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(scans.size(), 4u);
  EXPECT_EQ(src->skips().count(skip_reason::kMalformedLcm), 3);
  EXPECT_EQ(src->skips().count(skip_reason::kLengthMismatch), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kDuplicateStamp), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kOutOfOrder), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kInvalidScan), 1);
  EXPECT_EQ(src->skipsByTopic().at("SCAN_a"), 7);
  EXPECT_NE(err.find("channel SCAN_a event 1"), std::string::npos) << err;
  EXPECT_NE(err.find("channel SCAN_a event 4"), std::string::npos) << err;
  const BeamCounts c = countBeams(scans[2]);
  EXPECT_EQ(c.returns, 1);    // 3.0
  EXPECT_EQ(c.no_return, 5);  // nan, inf, 0, 25 > max, 0.01 < min
  EXPECT_EQ(c.invalid, 1);    // -1
}

TEST(LcmLogSource, DamagedFramingResyncsAndCountsTruncation) {
  const std::string dir = testing::makeTempDir("lcmlog");
  const std::string path = dir + "/frames.lcmlog";
  {
    lcm::LogFile log(path, "w");
    for (int k = 0; k < 6; ++k) put(log, "SCAN_a", 1000000 + k * 100000, encode(toLcm(scanAt("a", 1000000 + k * 100000, k))));
  }
  std::vector<uint8_t> b = fixtures::readBytes(path);
  const std::size_t ev = b.size() / 6;  // all events have the same size
  // Damage the sync word of event 2 and cut the last event short.
  b[2 * ev] = 0;
  b.resize(b.size() - 10);
  fixtures::writeBytes(path, b);
  SourceOptions opt;
  opt.quiet = true;
  auto src = openRecording(path, opt);
  const auto scans = readAllScans(*src);
  ASSERT_EQ(scans.size(), 4u);
  EXPECT_EQ(scans[2].seq, 3);
  EXPECT_EQ(src->skips().count(skip_reason::kCorruptFile), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kTruncated), 1);
}

TEST(LcmScanCodec, DecodeScanTRejectsBadLengthsWithoutAllocating) {
  std::vector<uint8_t> buf = encode(toLcm(scanAt("abc", 5, 1)));
  laflector_lcm::scan_t m{};
  std::string err;
  ASSERT_TRUE(decodeScanT(buf.data(), buf.size(), m, err)) << err;
  EXPECT_EQ(m.nranges, 20);
  for (std::size_t cut = 0; cut < buf.size(); ++cut) {
    EXPECT_FALSE(decodeScanT(buf.data(), cut, m, err)) << cut;
  }
  std::vector<uint8_t> neg = buf;
  const std::size_t at = 8 + 8 + 8 + 4 + 4 + 20;  // nranges after "abc\0"
  neg[at] = 0xff;
  EXPECT_FALSE(decodeScanT(neg.data(), neg.size(), m, err));
  EXPECT_NE(err.find("nranges"), std::string::npos) << err;
}

}  // namespace
}  // namespace laflector::sensors
