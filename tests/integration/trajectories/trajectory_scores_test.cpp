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

/// sim_args: laflector-sim's scene flags (--trajectories FILE ... or --scenario NAME --run K).
Scores scoreScene(const std::string& sim_args, const std::string& dir) {
  const std::string bin = testing::binDir() + "/";
  auto run = [](const std::string& cmd) {
    const auto r = testing::runCommand(cmd, 300);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
  };
  run(bin + "laflector-sim " + sim_args + " --out " + dir);
  // The site's empty-site reference from the scene's empty_scans.lcmlog, as
  // a user makes one (and as scripts/tracker_scores.sh does).
  run(bin + "laflector-map --site " + dir + "/site.yaml --input " + dir + "/empty_scans.lcmlog --out " + dir +
      "/reference --reference --quiet");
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
  std::cout << sim_args << ": MOTA " << s.mota << " IDF1 "
            << s.idf1 << " IDSW " << s.id_switches << " standing " << s.standing << " min " << s.standing_min
            << " mean " << s.standing_mean << "\n";
  return s;
}

// Issue 13's targets are MOTA >= 0.95, IDF1 >= 0.90 and recall >= 0.95 of
// every person standing for the whole window. The floors below are the
// tracker's levels when this test was written (18 Dec 2026), so main stays
// green; raise them towards the targets as the tracker reaches them. With
// the empty-site reference (scoreScene makes it) every person standing for
// the whole window is at the target (standing floors 0.95; measured 0.986
// on the seq_hotel stretch, 0.999 on groups).
struct Floor {
  const char* file;    // trajectories/<file>_obsmat.txt, or "" for a built-in scenario
  const char* args;    // --window START,DUR ("" = the densest 60 s), or the scenario's flags
  double mota, idf1;
  int64_t standing;     // people standing for the whole window
  double standing_min;  // their lowest recall (ignored without standing people)
};

TEST(TrajectoryScores, TodaysLevelsAreFloorsRaiseThemToTheIssue13Targets) {
  const Floor floors[] = {
      // Measured (session 6, merged-blob association + births from the first
      // detection + no rows past the last one): 0.984 / 0.890, 0.983 / 0.904,
      // 0.990 / 0.950, the stretch 0.995 / 0.983 (standing min 1.0), groups 1 / 1.
      // Session 7 (the swap repair judges a track born after an encounter in
      // which one track ended): seq_eth 0.984 / 0.896, the rest unchanged.
      {"eth_seq_eth", "", 0.98, 0.89, 0, 0.0},
      {"eth_seq_hotel", "", 0.98, 0.90, 0, 0.0},
      {"ucy_zara01", "", 0.98, 0.94, 0, 0.0},
      // 18.4 s of seq_hotel in which people 361, 369 and 371 stand throughout.
      {"eth_seq_hotel", "--window 644.84,18.4", 0.99, 0.97, 3, 0.99},
      // Three groups stand talking for minutes, one of them from the first scan to the last.
      {"", "--scenario groups --run 1", 0.99, 0.99, 3, 0.99},
  };
  const std::string tmp = testing::makeTempDir("trajectory_scores");
  int k = 0;
  for (const auto& f : floors) {
    SCOPED_TRACE(std::string(f.file) + " " + f.args);
    std::string sim_args = f.args;
    if (*f.file) {
      const std::string path = testing::dataFile(std::string("trajectories/") + f.file + "_obsmat.txt");
      if (path.empty()) {
        std::cout << "skipped (no ../shared/data): " << f.file << "\n";
        continue;
      }
      sim_args = "--trajectories " + path + " --sensors 4 " + sim_args;
    }
    const Scores s = scoreScene(sim_args, tmp + "/scene" + std::to_string(k++));
    EXPECT_GE(s.mota, f.mota);
    EXPECT_GE(s.idf1, f.idf1);
    EXPECT_EQ(s.standing, f.standing);
    if (f.standing > 0) {
      EXPECT_GE(s.standing_min, f.standing_min);
    }
  }
}

}  // namespace
}  // namespace laflector
