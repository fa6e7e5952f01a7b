#include "eval/lcm_io.h"

#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "common/error.h"
#include "eval/evaluate.h"
#include "laflector_lcm/ground_truth_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "testing/test_util.h"

namespace laflector::eval {
namespace {

template <typename Msg>
void writeMsg(lcm::LogFile& log, const std::string& channel, int64_t utime, const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  ASSERT_EQ(log.writeEvent(&ev), 0);
}

laflector_lcm::track_t track(int64_t id, int8_t state, double x, double y) {
  laflector_lcm::track_t t{};
  t.id = id;
  t.state = state;
  t.x = x;
  t.y = y;
  t.vx = 10;
  t.nsensors = 0;
  return t;
}

/// The perfect fixture (one person at (i, 0), t = i / 10) as an LCM log, plus
/// a tentative track far away, an invisible GT person and a corrupt message.
std::string writeLog() {
  const std::string path = testing::makeTempDir("eval_lcm") + "/run.lcmlog";
  lcm::LogFile log(path, "w");
  for (int i = 0; i < 5; ++i) {
    const int64_t utime = 1000000LL * 1700000000 + 100000LL * i;  // absolute clock
    laflector_lcm::ground_truth_t gt{};
    gt.utime = utime;
    gt.npeople = 2;
    gt.person_id = {1, 2};
    gt.x = {static_cast<double>(i), 50.0};
    gt.y = {0.0, 50.0};
    gt.visible_plane = {1, 0};  // person 2 sits: not scored by default
    writeMsg(log, "GROUND_TRUTH", utime, gt);
    laflector_lcm::tracks_t m{};
    m.utime = utime + 20000;  // 0.02 s late: within the default tolerance
    m.update_seq = i;
    m.tracks = {track(7, laflector_lcm::track_t::STATE_CONFIRMED, i, 0.0),
                track(9, laflector_lcm::track_t::STATE_TENTATIVE, 10.0, 10.0)};
    m.ntracks = 2;
    writeMsg(log, "TRACKS", utime + 20000, m);
  }
  uint8_t junk[3] = {1, 2, 3};
  lcm::LogEvent ev{0, 0, "TRACKS", 3, junk};
  log.writeEvent(&ev);
  return path;
}

TEST(LcmIoTest, ReadsConfirmedTracksAndVisibleGroundTruth) {
  const std::string path = writeLog();
  ASSERT_TRUE(isLcmLog(path));
  const auto tracks = readTracksLcmLog(path, {});
  ASSERT_EQ(tracks.samples.size(), 5u);
  EXPECT_EQ(tracks.samples[0].track_id, "7");
  EXPECT_NEAR(tracks.samples[1].t_s, 1700000000.12, 1e-6);
  EXPECT_EQ(tracks.skips.count("undecodable tracks_t"), 1);
  const auto gt = readGroundTruthLcmLog(path);
  ASSERT_EQ(gt.samples.size(), 10u);
  EXPECT_TRUE(gt.samples[0].in_scan_plane);
  EXPECT_FALSE(gt.samples[1].in_scan_plane);

  // By default the sitting person is scored: 5 misses, MOTA 0.5.
  const auto all_rows = evaluate(gt.samples, tracks.samples, {});
  EXPECT_EQ(all_rows.mot.misses, 5);
  EXPECT_NEAR(all_rows.mot.mota, 0.5, 1e-12);
  EvalOptions o;
  o.gt_filter.exclude_sitting = true;
  const auto r = evaluate(gt.samples, tracks.samples, o);
  EXPECT_EQ(r.mot.matches, 5);
  EXPECT_NEAR(r.mot.mota, 1.0, 1e-12);
  // All states: the tentative track is 5 false positives.
  LcmTracksOptions all;
  all.states = parseTrackStates("all");
  const auto r2 = evaluate(gt.samples, readTracksLcmLog(path, all).samples, o);
  EXPECT_EQ(r2.mot.false_positives, 5);
  EXPECT_NEAR(r2.mot.mota, 0.0, 1e-12);
}

TEST(LcmIoTest, ErrorsNameTheFileAndChannel) {
  const std::string path = writeLog();
  LcmTracksOptions o;
  o.channel = "NO_SUCH";
  try {
    readTracksLcmLog(path, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NO_SUCH"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_FALSE(isLcmLog(testing::sourceDir() + "/tests/data/eval/perfect_gt.csv"));
  EXPECT_THROW(parseTrackStates("confirmed,bogus"), ConfigError);
  EXPECT_EQ(parseTrackStates("confirmed,coasting"), (std::set<int>{1, 2}));
  EXPECT_EQ(parseTrackStates("confirmed,occluded"), (std::set<int>{1, 4}));
  EXPECT_EQ(LcmTracksOptions{}.states, (std::set<int>{1, 4}));  // the people laflector-tracker publishes
}

}  // namespace
}  // namespace laflector::eval
