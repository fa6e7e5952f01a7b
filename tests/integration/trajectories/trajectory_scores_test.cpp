// The tracker on real pedestrian trajectories, run exactly as
// scripts/tracker_scores.sh runs it: laflector-sim --trajectories (4 LiDARs)
// -> laflector-tracker --options maps/tracker_sim.yaml -> laflector-eval
// --exclude-unseen --exclude-sitting. Skips when ../shared/data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "testing/test_util.h"

namespace laflector {
namespace {

struct Scores {
  double mota = 0, idf1 = 0;
  int64_t id_switches = 0, standing = 0;
  double standing_min = NAN, standing_mean = NAN;
};

Scores scoreTrajectories(const std::string& file, const std::string& window, const std::string& dir) {
  const std::string bin = testing::binDir() + "/";
  auto run = [](const std::string& cmd) {
    const auto r = testing::runCommand(cmd, 300);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
  };
  run(bin + "laflector-sim --trajectories " + file + (window.empty() ? "" : " --window " + window) +
      " --sensors 4 --out " + dir);
  run(bin + "laflector-tracker --site " + dir + "/site.yaml --input " + dir + "/scans.lcmlog --tracks-csv " + dir +
      "/tracks.csv --options " + testing::sourceDir() + "/maps/tracker_sim.yaml --quiet");
  run(bin + "laflector-eval --gt " + dir + "/gt_tracks.csv --tracks " + dir +
      "/tracks.csv --exclude-unseen --exclude-sitting --json " + dir + "/eval.json --quiet");
  const auto j = nlohmann::json::parse(testing::readFile(dir + "/eval.json"));
  Scores s;
  s.mota = j.at("mota").get<double>();
  s.idf1 = j.at("idf1").get<double>();
  s.id_switches = j.at("id_switches").get<int64_t>();
  const auto& st = j.at("standing_recall");
  s.standing = st.at("people").get<int64_t>();
  if (s.standing > 0) {
    s.standing_min = st.at("min").get<double>();
    s.standing_mean = st.at("mean").get<double>();
  }
  std::cout << file << (window.empty() ? " densest 60 s" : " window " + window) << ": MOTA " << s.mota << " IDF1 "
            << s.idf1 << " IDSW " << s.id_switches << " standing " << s.standing << " min " << s.standing_min
            << " mean " << s.standing_mean << "\n";
  return s;
}

// Issue 13's targets are MOTA >= 0.95, IDF1 >= 0.90 and recall >= 0.95 of
// every person standing for the whole window. The floors below are the
// tracker's levels when this test was written (18 Dec 2026), so main stays
// green; raise them towards the targets as the tracker reaches them.
struct Floor {
  const char* file;
  const char* window;  // "" = the densest 60 s
  double mota, idf1;
  int64_t standing;     // people standing for the whole window
  double standing_min;  // their lowest recall (ignored without standing people)
};

TEST(TrajectoryScores, TodaysLevelsAreFloorsRaiseThemToTheIssue13Targets) {
  const Floor floors[] = {
      {"eth_seq_eth", "", 0.93, 0.84, 0, 0.0},
      {"eth_seq_hotel", "", 0.92, 0.86, 0, 0.0},
      {"ucy_zara01", "", 0.94, 0.88, 0, 0.0},
      // The minute of seq_hotel around 650 s: people 361, 369 and 371 stand throughout.
      {"eth_seq_hotel", "644.84,18.4", 0.82, 0.88, 3, 0.18},
  };
  const std::string tmp = testing::makeTempDir("trajectory_scores");
  int scored = 0;
  for (const auto& f : floors) {
    SCOPED_TRACE(std::string(f.file) + " " + f.window);
    const std::string path = testing::dataFile(std::string("trajectories/") + f.file + "_obsmat.txt");
    if (path.empty()) continue;
    const Scores s = scoreTrajectories(path, f.window, tmp + "/" + f.file + (*f.window ? "_window" : ""));
    EXPECT_GE(s.mota, f.mota);
    EXPECT_GE(s.idf1, f.idf1);
    EXPECT_EQ(s.standing, f.standing);
    if (f.standing > 0) {
      EXPECT_GE(s.standing_min, f.standing_min);
    }
    ++scored;
  }
  if (scored == 0) GTEST_SKIP() << "no trajectories in " << testing::dataDir();
}

}  // namespace
}  // namespace laflector
