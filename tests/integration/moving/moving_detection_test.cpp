// What is a person when the sensor moves (issue 14 part 4), through the apps
// as a user runs them: laflector-sim --scenario robot -> laflector-tracker
// (the site the simulator writes: platform on its odometry, localized in the
// world's map) -> laflector-eval; and person_following_outdoor (a moving
// laser, no odometry) scored in the laser frame against its labels.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "testing/test_util.h"

namespace laflector {
namespace {

std::string bin(const std::string& app) { return testing::binDir() + "/laflector-" + app; }

nlohmann::json run(const std::string& command, const std::string& json) {
  const auto r = testing::runCommand(command, 240);
  EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.output;
  return nlohmann::json::parse(testing::readFile(json));
}

void mustRun(const std::string& command) {
  const auto r = testing::runCommand(command, 240);
  ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.output;
}

std::set<std::string> trackIds(const std::string& csv) {
  std::istringstream in(testing::readFile(csv));
  std::set<std::string> ids;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    if (a != std::string::npos && b != std::string::npos) ids.insert(line.substr(a + 1, b - a - 1));
  }
  return ids;
}

TEST(MovingDetection, RobotAmongPeopleIsTrackedInTheSiteFrame) {
  const std::string dir = testing::makeTempDir("moving_robot");
  const std::string opts = " --options " + testing::sourceDir() + "/maps/tracker_sim.yaml --quiet";
  mustRun(bin("sim") + " --scenario robot --run 2 --out " + dir + "/r2");
  mustRun(bin("tracker") + " --site " + dir + "/r2/site.yaml --input " + dir + "/r2/scans.lcmlog --tracks-csv " + dir +
          "/r2/tracks.csv" + opts);
  const auto j = run(bin("eval") + " --quiet --exclude-unseen --exclude-sitting --gt " + dir + "/r2/gt_tracks.csv --tracks " +
                         dir + "/r2/tracks.csv --json " + dir + "/r2/eval.json",
                     dir + "/r2/eval.json");
  std::printf("robot run 2: MOTA %.3f IDF1 %.3f IDSW %d unmatched tracks %d\n", j["mota"].get<double>(),
              j["idf1"].get<double>(), j["id_switches"].get<int>(), j["unmatched_tracks"].get<int>());
  // Issue 14's targets (measured 0.942 / 0.870 on run 2, the hardest of the five).
  EXPECT_GE(j["mota"].get<double>(), 0.90);
  EXPECT_GE(j["idf1"].get<double>(), 0.85);
  EXPECT_EQ(j["unmatched_tracks"].get<int>(), 0);
}

TEST(MovingDetection, EmptyRobotWorldGivesNoConfirmedTrack) {
  const std::string dir = testing::makeTempDir("moving_empty");
  mustRun(bin("sim") + " --scenario robot_empty --run 4 --duration 30 --out " + dir + "/e");
  mustRun(bin("tracker") + " --quiet --site " + dir + "/e/site.yaml --input " + dir + "/e/scans.lcmlog --tracks-csv " +
          dir + "/e/tracks.csv --options " + testing::sourceDir() + "/maps/tracker_sim.yaml");
  EXPECT_TRUE(trackIds(dir + "/e/tracks.csv").empty());
}

TEST(MovingDetection, PersonFollowingOutdoorScoredInTheLaserFrame) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/person_following_outdoor.bag.zip");
  LAFLECTOR_REQUIRE_DATA(labels, "labels/person_following_outdoor_gt.csv");
  const std::string dir = testing::makeTempDir("moving_following");
  {
    FILE* f = std::fopen((dir + "/site.yaml").c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs("platform: {ego_motion: scan_matching}\nsensors:\n  - name: laser\n    topic: /scan_base2\n", f);
    std::fclose(f);
    f = std::fopen((dir + "/detector.yaml").c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs("detector: trees\n", f);
    std::fclose(f);
  }
  const auto tr = testing::runCommand(bin("tracker") + " --site " + dir + "/site.yaml --input " + bag +
                                          " --tracks-csv " + dir + "/tracks.csv --platform-poses-csv " + dir +
                                          "/poses.csv --detector-options " + dir + "/detector.yaml --summary-json " + dir +
                                          "/summary.json",
                                      240);
  ASSERT_EQ(tr.exit_code, 0) << tr.output;
  // Scan matching trusts no match on this scan (86 deg, 5.6 m, sunlit
  // speckle): the ego-motion is poor from the first second on, said on
  // stderr and in the summary, never a pose at the origin called ok.
  EXPECT_NE(tr.output.find("ego-motion poor since t="), std::string::npos) << tr.output;
  const auto summary = nlohmann::json::parse(testing::readFile(dir + "/summary.json"));
  const auto& plat = summary["platform"];
  EXPECT_GT(plat["ego_motion_poor_scans"].get<double>(), 0.99 * plat["posed_scans"].get<double>());
  EXPECT_EQ(plat["ego_motion_poor_spells"].get<int>(), 1);
  // The track that walked out past the edge of the view and the one the
  // detector missed for 1.4 s (lifecycle.recall_window_s).
  EXPECT_EQ(plat["identities_recalled"].get<int>(), 2);
  const auto& qs = plat["quality_per_second"];
  EXPECT_GE(qs.size(), 715u);
  int poor_seconds = 0;
  for (const auto& q : qs) poor_seconds += q["state"].get<std::string>() == "poor";
  EXPECT_GE(poor_seconds, static_cast<int>(qs.size()) - 2);
  const auto j = run(bin("eval") + " --quiet --gt-labels " + labels + " --tracks " + dir + "/tracks.csv --platform-poses " +
                         dir + "/poses.csv --json " + dir + "/eval.json",
                     dir + "/eval.json");
  const auto& p = j["persons"].at(0);
  const double tracked = p["matched"].get<double>() / p["frames"].get<double>();
  const double per_min = 60.0 * j["unmatched_tracks"].get<double>() / j["scored_span_s"].get<double>();
  std::printf("person_following_outdoor: followed person in %.1f %% of %d labelled scans, %d identity changes, "
              "mean error %.3f m, %.1f false tracks per minute\n",
              100.0 * tracked, p["frames"].get<int>(), p["id_switches"].get<int>(), j["motp_m"].get<double>(), per_min);
  // Issue 14: >= 95 %, <= 0.10 m, <= 2 identity changes, < 1 false track per
  // minute; measured 99.1 %, 0.074 m, 1 and 0.9 (11 tracks in 720 s; before
  // moving.cluster_min_width_m: 88 and 15.7). The one change follows the
  // person being out of view (unlabelled) for 86 s; the two that followed 3 s
  // out past the edge of the field of view and a 1.4 s miss in view take
  // their identity back (lifecycle.recall_window_s; 3 changes without).
  EXPECT_GE(tracked, 0.95);
  EXPECT_LE(j["motp_m"].get<double>(), 0.08);
  EXPECT_LE(p["id_switches"].get<int>(), 1);
  EXPECT_LT(per_min, 1.0);
}

}  // namespace
}  // namespace laflector
