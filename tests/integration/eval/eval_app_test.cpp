// Runs build/bin/laflector-eval exactly as outside tools do and checks its JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "laflector_lcm/ground_truth_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "testing/test_util.h"

namespace laflector::eval {
namespace {

std::string fixture(const std::string& name) { return testing::sourceDir() + "/tests/data/eval/" + name; }
std::string app() { return testing::binDir() + "/laflector-eval"; }

TEST(EvalAppTest, ATrackNeverOnAPersonIsCountedUnmatchedOverTheScoredSpan) {
  const std::string json = testing::makeTempDir("eval_app") + "/fp.json";
  const auto r = testing::runCommand(app() + " --quiet --gt " + fixture("false_positive_gt.csv") + " --tracks " +
                                     fixture("false_positive_tracks.csv") + " --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(json));
  EXPECT_EQ(j.at("num_tracks").get<int>(), 2);
  EXPECT_EQ(j.at("unmatched_tracks").get<int>(), 1);  // track 2 stands 14 m from the person
  EXPECT_NEAR(j.at("scored_span_s").get<double>(), 0.4, 1e-9);
}

TEST(EvalAppTest, OutsideFormWritesTheRequiredJsonKeys) {
  const std::string json = testing::makeTempDir("eval_app") + "/out.json";
  const auto r = testing::runCommand(app() + " --gt " + fixture("crossing_switch_gt.csv") + " --tracks " +
                                     fixture("crossing_switch_tracks.csv") + " --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(json));
  // Hand-computed in tests/data/eval/README.md.
  EXPECT_NEAR(j.at("mota").get<double>(), 1.0 - 1.0 / 12, 1e-9);
  EXPECT_NEAR(j.at("motp_m").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("idf1").get<double>(), 0.75, 1e-9);
  EXPECT_EQ(j.at("id_switches").get<int>(), 1);
  EXPECT_EQ(j.at("false_positives").get<int>(), 0);
  EXPECT_EQ(j.at("misses").get<int>(), 0);
  EXPECT_EQ(j.at("matches").get<int>(), 12);
  EXPECT_NEAR(j.at("hota").get<double>(), std::sqrt(0.75), 1e-9);
  EXPECT_NEAR(j.at("deta").get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j.at("assa").get<double>(), 0.75, 1e-9);
  EXPECT_EQ(j.at("fragmentations").get<int>(), 0);
  EXPECT_EQ(j.at("mostly_tracked").get<int>(), 2);
  EXPECT_EQ(j.at("num_frames").get<int>(), 6);
  EXPECT_EQ(j.at("num_gt_people").get<int>(), 2);
  EXPECT_EQ(j.at("num_tracks").get<int>(), 3);
  EXPECT_EQ(j.at("unmatched_tracks").get<int>(), 0);  // the switch's new track is matched
  EXPECT_NEAR(j.at("petra_mean_m").get<double>(), 0.0, 1e-12);
  EXPECT_FALSE(j.at("paper").at("pass").get<bool>());
  ASSERT_EQ(j.at("persons").size(), 2u);
  EXPECT_EQ(j.at("persons")[0].at("person_id").get<int>(), 1);
  EXPECT_EQ(j.at("persons")[0].at("id_switches").get<int>(), 1);
  // The table on stdout carries the same figures.
  EXPECT_NE(r.output.find("0.917"), std::string::npos) << r.output;
}

TEST(EvalAppTest, OptionsChangeTheScore) {
  const std::string json = testing::makeTempDir("eval_app") + "/out.json";
  const auto r = testing::runCommand(app() + " --gt " + fixture("offset_gt.csv") + " --tracks " +
                                     fixture("offset_0_6_tracks.csv") + " --json " + json + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(testing::readFile(json));
  EXPECT_NEAR(j.at("mota").get<double>(), -1.0, 1e-9);
  EXPECT_TRUE(j.at("motp_m").is_null());
  EXPECT_EQ(j.at("misses").get<int>(), 5);
  EXPECT_EQ(j.at("false_positives").get<int>(), 5);
  EXPECT_TRUE(r.output.empty()) << r.output;
  const auto r2 = testing::runCommand(app() + " --gt " + fixture("time_tolerance_gt.csv") + " --tracks " +
                                      fixture("time_tolerance_tracks.csv") + " --json " + json +
                                      " --time-tolerance-s 0.07 --threshold-m 0.5");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  j = nlohmann::json::parse(testing::readFile(json));
  EXPECT_EQ(j.at("matches").get<int>(), 4);
  EXPECT_NEAR(j.at("mota").get<double>(), 1.0, 1e-9);
}

TEST(EvalAppTest, AnEmptyTracksFileScoresEveryPersonAsMissed) {
  const std::string dir = testing::makeTempDir("eval_app");
  { std::ofstream(dir + "/tracks.csv") << "t,track_id,x,y,vx,vy\n"; }
  const auto r = testing::runCommand(app() + " --gt " + fixture("swap_gt.csv") + " --tracks " + dir +
                                     "/tracks.csv --json " + dir + "/out.json --png " + dir + "/err.png");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir + "/out.json"));
  EXPECT_EQ(j.at("misses").get<int>(), 12);
  EXPECT_EQ(j.at("matches").get<int>(), 0);
  EXPECT_NEAR(j.at("mota").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("petra_mean_m").get<double>(), 5.6, 1e-12);
  EXPECT_FALSE(cv::imread(dir + "/err.png").empty());
}

TEST(EvalAppTest, BadInputIsOneLineAndExitCodeOne) {
  const std::string dir = testing::makeTempDir("eval_app");
  const auto r = testing::runCommand(app() + " --gt " + dir + "/missing.csv --tracks " +
                                     fixture("perfect_tracks.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("laflector-eval: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
}

template <typename Msg>
void writeMsg(lcm::LogFile& log, const std::string& channel, int64_t utime, const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev{0, utime, channel, static_cast<int32_t>(buf.size()), buf.data()};
  log.writeEvent(&ev);
}

TEST(EvalAppTest, ScoresTheTracksChannelOfAnLcmLogAndDrawsThePng) {
  // Two people 3 m apart for 20 frames at 10 Hz; the tracker's TRACKS log has
  // them 0.1 m off, loses person 2 for frames 10..14 and calls it track 12 after.
  const std::string dir = testing::makeTempDir("eval_app");
  {
    lcm::LogFile log(dir + "/run.lcmlog", "w");
    for (int i = 0; i < 20; ++i) {
      const int64_t utime = 1700000000000000LL + 100000LL * i;
      laflector_lcm::ground_truth_t gt{};
      gt.utime = utime;
      gt.npeople = 2;
      gt.person_id = {1, 2};
      gt.x = {0.1 * i, 0.1 * i};
      gt.y = {0.0, 3.0};
      gt.visible_plane = {1, 1};
      writeMsg(log, "GROUND_TRUTH", utime, gt);
      laflector_lcm::tracks_t m{};
      m.utime = utime;
      for (int p = 0; p < 2; ++p) {
        if (p == 1 && i >= 10 && i < 15) continue;
        laflector_lcm::track_t t{};
        t.id = p == 0 ? 10 : (i < 10 ? 11 : 12);
        t.state = laflector_lcm::track_t::STATE_CONFIRMED;
        t.x = 0.1 * i;
        t.y = 3.0 * p + 0.1;
        t.nsensors = 0;
        m.tracks.push_back(t);
      }
      m.ntracks = static_cast<int32_t>(m.tracks.size());
      writeMsg(log, "TRACKS", utime, m);
    }
  }
  const auto r = testing::runCommand(app() + " --gt " + dir + "/run.lcmlog --tracks " + dir +
                                     "/run.lcmlog --json " + dir + "/out.json --png " + dir + "/err.png");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(dir + "/out.json"));
  // By hand: 40 GT samples, 35 matches at 0.1 m, 5 misses, 1 switch (11 -> 12),
  // 1 fragmentation; MOTA = 1 - (5 + 0 + 1) / 40 = 0.85. IDF1: 10 -> 1 (20),
  // 11 -> 2 (10) = 30 of 40 GT + 35 track samples: 60 / 75 = 0.8.
  EXPECT_EQ(j.at("matches").get<int>(), 35);
  EXPECT_EQ(j.at("misses").get<int>(), 5);
  EXPECT_EQ(j.at("id_switches").get<int>(), 1);
  EXPECT_EQ(j.at("fragmentations").get<int>(), 1);
  EXPECT_NEAR(j.at("mota").get<double>(), 0.85, 1e-9);
  EXPECT_NEAR(j.at("motp_m").get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(j.at("idf1").get<double>(), 0.8, 1e-9);
  // PeTra for person 2: 5 frames at the nearest other track (person 1's, 2.9 m off), 15 at 0.1 m.
  EXPECT_NEAR(j.at("persons")[1].at("petra_mean_m").get<double>(), (5 * std::hypot(0.0, 2.9) + 15 * 0.1) / 20, 1e-9);
  const cv::Mat img = cv::imread(dir + "/err.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1200);
}

TEST(EvalAppTest, DetectionModeWritesPrecisionAndRecall) {
  const std::string json = testing::makeTempDir("eval_app") + "/det.json";
  const auto r = testing::runCommand(app() + " --detections " + fixture("detection_detections.csv") + " --labels " +
                                     fixture("detection_labels.csv") + " --sensor front --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(json));
  EXPECT_NEAR(j.at("precision").get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(j.at("recall").get<double>(), 0.75, 1e-12);
  EXPECT_EQ(j.at("true_positives").get<int>(), 3);
  EXPECT_NE(r.output.find("precision 0.750"), std::string::npos) << r.output;
  const auto leg = testing::runCommand(app() + " --detections " + fixture("detection_detections.csv") + " --labels " +
                                       fixture("detection_labels.csv") + " --sensor front --per-leg --json " + json);
  ASSERT_EQ(leg.exit_code, 0) << leg.output;
  EXPECT_NEAR(nlohmann::json::parse(testing::readFile(json)).at("recall").get<double>(), 3.0 / 7.0, 1e-12);
}

}  // namespace
}  // namespace laflector::eval
