// laflector-tracker run exactly as outside tools run it, on real recordings
// and on the simulator's files, scored with laflector-eval.
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "testing/test_util.h"

namespace {

using laflector::testing::binDir;
using laflector::testing::makeTempDir;
using laflector::testing::readFile;
using laflector::testing::runCommand;

double jsonNumber(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1e9;
  return std::stod(m[1]);
}

std::string oneSensorSite(const std::string& dir) {
  const std::string path = dir + "/site.yaml";
  std::ofstream(path) << "sensors:\n  - name: lidar\n";  // no pose: identity; takes the recording's scan topic
  return path;
}

struct TrackerRun {
  int exit_code = -1;
  std::string output, summary;
};

TrackerRun track(const std::string& input, const std::string& dir, const std::string& site) {
  TrackerRun r;
  const auto res = runCommand(binDir() + "/laflector-tracker --site " + site + " --input " + input + " --tracks-csv " +
                                  dir + "/tracks.csv --summary-json " + dir + "/summary.json --quiet",
                              300);
  r.exit_code = res.exit_code;
  r.output = res.output;
  r.summary = readFile(dir + "/summary.json");
  return r;
}

TEST(TrackerCliTest, CountingExamplesUniqueTracksMatchLabels) {
  LAFLECTOR_REQUIRE_DATA(labels, "labels/counting_unique_people.csv");
  std::map<std::string, int> truth;
  std::istringstream in(readFile(labels));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto c = line.find(',');
    if (c != std::string::npos) truth[line.substr(0, c)] = std::stoi(line.substr(c + 1));
  }
  ASSERT_EQ(truth.size(), 8u);
  int exact = 0;
  for (const auto& [bag, n] : truth) {
    const std::string input = laflector::testing::dataFile("ros2/" + bag);
    ASSERT_FALSE(input.empty()) << bag;
    const std::string dir = makeTempDir("trk_" + bag);
    const TrackerRun r = track(input, dir, oneSensorSite(dir));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const int got = static_cast<int>(jsonNumber(r.summary, "unique_tracks"));
    std::cout << bag << ": " << got << " tracks, " << n << " people\n";
    exact += got == n;
    EXPECT_LE(std::abs(got - n), 1) << bag;
    EXPECT_LT(jsonNumber(r.summary, "max_on_static_s"), 1.0) << bag << ": a track sat on static structure";
  }
  // Issue 5: +-1 on all 8 (above) and exact on >= 6; issue 13: exact on all
  // 8. Before lifecycle.beside_attached example 8 counted 5 for 4 people
  // (docs/tracking.md, "Outlines cut by a tracked person").
  EXPECT_EQ(exact, 8);
}

TEST(TrackerCliTest, NoTrackSitsOnStaticStructureInStaticSensorRecordings) {
  // Every static-sensor ROS 1 recording, development and validation.
  const char* bags[] = {"ros1/stationary_legs_2to4_people.bag", "ros1/stationary_populated_1.bag",
                        "ros1/stationary_populated_2.bag", "ros1/stationary_populated_3.bag",
                        "ros1/corridor_sick_walkers.bag"};
  int ran = 0;
  for (const char* b : bags) {
    const std::string input = laflector::testing::dataFile(b);
    if (input.empty()) continue;
    ++ran;
    const std::string dir = makeTempDir("trk_static");
    const TrackerRun r = track(input, dir, oneSensorSite(dir));
    ASSERT_EQ(r.exit_code, 0) << b << ": " << r.output;
    const double s = jsonNumber(r.summary, "max_on_static_s");
    std::cout << b << ": " << jsonNumber(r.summary, "unique_tracks") << " tracks, longest on static structure " << s
              << " s, " << jsonNumber(r.summary, "scans") << " scans in " << jsonNumber(r.summary, "wall_s") << " s\n";
    EXPECT_GE(s, 0.0);
    // Issue 13: no confirmed track on static structure for more than 1 s,
    // measured against the site's evidence grid (the cells it holds as
    // static by the end of the run). Before the grid was used for tracking,
    // the same measure gave 61.1 s (stationary_legs: a track held on a wall
    // at (3.65, 3.95)), 2.40 / 2.13 / 2.26 s (populated_1/2/3, a wall at
    // (-1.4, 2.6)); with it 0.10 / 0.13 / 0.26 / 0.13 s.
    EXPECT_LT(s, 1.0) << b;
    EXPECT_GT(jsonNumber(r.summary, "evidence_static_cells"), 50) << b << ": the evidence grid holds the walls";
    EXPECT_GT(jsonNumber(r.summary, "unique_tracks"), 0) << b;
  }
  if (ran == 0) GTEST_SKIP() << "no ROS 1 recordings";
}

TEST(TrackerCliTest, SimulatedLcmLogTrackedAndScoredByEval) {
  const std::string dir = makeTempDir("trk_sim");
  auto sim = runCommand(binDir() + "/laflector-sim --scenario two --run 1 --out " + dir + "/sim --duration 15", 300);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const TrackerRun r = track(dir + "/sim/scans.lcmlog", dir, dir + "/sim/site.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(jsonNumber(r.summary, "unique_tracks"), 2);
  EXPECT_EQ(jsonNumber(r.summary, "max_concurrent"), 2);
  EXPECT_GT(jsonNumber(r.summary, "scans"), 300);
  EXPECT_GE(jsonNumber(r.summary, "wall_s"), 0.0);
  const std::string head = readFile(dir + "/tracks.csv").substr(0, 21);
  EXPECT_EQ(head, "t,track_id,x,y,vx,vy,");
  auto ev = runCommand(binDir() + "/laflector-eval --gt " + dir + "/sim/gt_tracks.csv --tracks " + dir +
                           "/tracks.csv --exclude-unseen --json " + dir + "/eval.json",
                       120);
  ASSERT_EQ(ev.exit_code, 0) << ev.output;
  const std::string js = readFile(dir + "/eval.json");
  EXPECT_GE(jsonNumber(js, "mota"), 0.95) << ev.output;
  EXPECT_GE(jsonNumber(js, "idf1"), 0.95) << ev.output;
  EXPECT_EQ(jsonNumber(js, "id_switches"), 0);
}

// A person walks behind a shelf, hidden from both sensors for 1.2-1.5 s. The
// default CSV (smoothed) has rows all along, the hidden ones in state
// occluded on the path between going out of sight and coming back; the
// paper criteria pass scoring every ground-truth row. --no-smooth writes the
// online estimate: occluded rows at the (lagging) prediction.
TEST(TrackerCliTest, HiddenPersonHasOccludedRowsSmoothedByDefault) {
  const std::string dir = makeTempDir("trk_behind");
  auto sim = runCommand(binDir() + "/laflector-sim --scenario behind --run 1 --out " + dir + "/sim", 300);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  auto run = [&](const std::string& extra, const std::string& stem) {
    auto r = runCommand(binDir() + "/laflector-tracker --site " + dir + "/sim/site.yaml --input " + dir +
                            "/sim/scans.lcmlog --options " + laflector::testing::sourceDir() +
                            "/maps/tracker_sim.yaml --tracks-csv " + dir + "/" + stem + ".csv --summary-json " + dir +
                            "/" + stem + ".json --quiet " + extra,
                        300);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    auto ev = runCommand(binDir() + "/laflector-eval --gt " + dir + "/sim/gt_tracks.csv --tracks " + dir + "/" + stem +
                             ".csv --exclude-sitting --json " + dir + "/" + stem + "_eval.json --quiet",
                         120);
    EXPECT_EQ(ev.exit_code, 0) << ev.output;
    return readFile(dir + "/" + stem + "_eval.json");
  };
  const std::string smoothed = run("", "smoothed"), online = run("--no-smooth", "online");
  const std::string summary = readFile(dir + "/smoothed.json");
  EXPECT_NE(summary.find("\"smoothed\": true"), std::string::npos);
  EXPECT_GT(jsonNumber(summary, "occluded_rows"), 5);
  EXPECT_GT(jsonNumber(summary, "smoother_max_held"), 0);
  EXPECT_NE(readFile(dir + "/online.json").find("\"smoothed\": false"), std::string::npos);
  EXPECT_GT(jsonNumber(readFile(dir + "/online.json"), "occluded_rows"), 5);
  EXPECT_NE(readFile(dir + "/smoothed.csv").find(",occluded,"), std::string::npos);
  // Smoothed: MOTA 0.987, the paper criteria pass (before: no rows while
  // hidden, MOTA 0.850, positioning failed); online: MOTA 0.793.
  EXPECT_GE(jsonNumber(smoothed, "mota"), 0.98) << smoothed;
  EXPECT_NE(smoothed.find("\"positioning_pass\": true"), std::string::npos);
  EXPECT_LT(jsonNumber(online, "mota"), jsonNumber(smoothed, "mota"));
}

TEST(TrackerCliTest, BadInputsFailWithOneLine) {
  const std::string dir = makeTempDir("trk_bad");
  const std::string site = oneSensorSite(dir);
  auto r = runCommand(binDir() + "/laflector-tracker --site " + site + " --input /nonexistent.bag --tracks-csv " + dir +
                      "/t.csv", 30);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("laflector-tracker: "), std::string::npos);
  std::ofstream(dir + "/bad.yaml") << "lifecycle:\n  confirm_hitz: 3\n";
  r = runCommand(binDir() + "/laflector-tracker --site " + site + " --input " + dir + " --options " + dir +
                 "/bad.yaml --tracks-csv " + dir + "/t.csv", 30);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("confirm_hitz"), std::string::npos) << r.output;
}

}  // namespace
