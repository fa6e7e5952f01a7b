// laflector-tracker's offline output, byte for byte: the speed and memory
// work (issue 16: rows streamed to disk, the summary from running
// statistics, --threads, several --inputs) must not change a single track.
// The digests below were recorded with the code before that work (main at
// 480a24a); a change of the tracking itself changes them too: say so in the
// commit and record the new values. Session 6 (crowd2): the demo scene's
// CSV and summary (maps/tracker_sim.yaml: merged-blob association, births
// from the first detection, no rows past the last one) and every summary (two
// new fields, smoother_dropped_tail / smoother_filled_births); the real
// recording's CSV is unchanged. Session 7 (sites3): stationary_legs' CSV and
// summary (lifecycle.beside_attached and weak_clutter_ignored: 7 -> 4 tracks for
// 2-4 people).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/test_util.h"

namespace {

using laflector::testing::binDir;
using laflector::testing::makeTempDir;
using laflector::testing::readFile;
using laflector::testing::runCommand;
using laflector::testing::sourceDir;

// FNV-1a 64 of a text, as 16 hex digits.
std::string fnv(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The summary without what differs between runs and folders (the wall time,
// scans/s, the input, site and options paths).
std::string summaryDigest(const std::string& path) {
  std::istringstream in(readFile(path));
  std::string line, kept;
  while (std::getline(in, line)) {
    bool skip = false;
    for (const char* key : {"\"wall_s\"", "\"scans_per_s\"", "\"input\"", "\"site\"", "\"options\""})
      skip = skip || line.find(key) != std::string::npos;
    if (!skip) kept += line + "\n";
  }
  return fnv(kept);
}

struct Digests {
  std::string csv, summary;
};

Digests trackDigests(const std::string& args, const std::string& dir, const std::string& stem) {
  const std::string csv = dir + "/" + stem + ".csv", js = dir + "/" + stem + ".json";
  const auto r = runCommand(binDir() + "/laflector-tracker " + args + " --tracks-csv " + csv + " --summary-json " + js +
                                " --quiet",
                            300);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.output;
  return {fnv(readFile(csv)), summaryDigest(js)};
}

// The demo's scene (scripts/demo.sh: 4 LiDARs, 6 people, 60 s) with its
// true site.
std::string simulateMulti(const std::string& dir) {
  const auto sim = runCommand(binDir() + "/laflector-sim --scenario multi --run 1 --out " + dir + "/sim", 300);
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  return "--site " + dir + "/sim/site.yaml --input " + dir + "/sim/scans.lcmlog --options " + sourceDir() +
         "/maps/tracker_sim.yaml";
}

std::string oneSensorSite(const std::string& dir) {
  const std::string path = dir + "/one.yaml";
  std::ofstream(path) << "sensors:\n  - name: lidar\n";
  return path;
}

TEST(OfflineOutput, DemoSceneTracksAndSummaryUnchanged) {
  const std::string dir = makeTempDir("offline_out_demo");
  const std::string args = simulateMulti(dir);
  const Digests d = trackDigests(args + " --tracks-png " + dir + "/tracks.png", dir, "tracks");
  // 7 tracks.
  EXPECT_EQ(d.csv, "bb249afd1813838f") << "the tracks CSV of the demo scene changed";
  EXPECT_EQ(d.summary, "3ce248c31e8c4672") << "the summary of the demo scene changed:\n"
                                           << readFile(dir + "/tracks.json");
  EXPECT_GT(std::filesystem::file_size(dir + "/tracks.png"), 10000u);
  std::filesystem::remove_all(dir);
}

TEST(OfflineOutput, RealRecordingTracksAndSummaryUnchanged) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/stationary_legs_2to4_people.bag");
  const std::string dir = makeTempDir("offline_out_real");
  const Digests d = trackDigests("--site " + oneSensorSite(dir) + " --input " + bag, dir, "tracks");
  EXPECT_EQ(d.csv, "858f752a72d468e2") << "the tracks CSV of stationary_legs changed";
  EXPECT_EQ(d.summary, "31d29312eca2d4fa") << "the summary of stationary_legs changed:\n"
                                           << readFile(dir + "/tracks.json");
  std::filesystem::remove_all(dir);
}

// --threads N: the recording decoded on a thread of its own, the outputs
// written on another; the bytes out do not depend on N.
TEST(OfflineOutput, SameBytesForAnyThreadCount) {
  const std::string dir = makeTempDir("offline_out_threads");
  const std::string sim = simulateMulti(dir);
  for (const char* n : {"1", "2", "4"}) {
    const Digests d = trackDigests(sim + " --threads " + n, dir, std::string("multi_") + n);
    EXPECT_EQ(d.csv, "bb249afd1813838f") << "demo scene, --threads " << n;
    EXPECT_EQ(d.summary, "3ce248c31e8c4672") << "demo scene, --threads " << n;
  }
  if (const std::string bag = laflector::testing::dataFile("ros1/stationary_legs_2to4_people.bag"); !bag.empty()) {
    for (const char* n : {"1", "2", "4"}) {
      const Digests d = trackDigests("--site " + oneSensorSite(dir) + " --input " + bag + " --threads " + n, dir,
                                     std::string("legs_") + n);
      EXPECT_EQ(d.csv, "858f752a72d468e2") << "stationary_legs, --threads " << n;
      EXPECT_EQ(d.summary, "31d29312eca2d4fa") << "stationary_legs, --threads " << n;
    }
  }
  std::filesystem::remove_all(dir);
}

// --threads N also runs the sensors' extraction side by side, in both
// passes (TrackerPipeline::warmUpScans / addScans: segments of scans that
// read one evidence grid): the crowd hall (6 LiDARs, 30 people), where a
// sensor's scans interleave with five others', gives the bytes of
// --threads 1 for every N, odd ones and more threads than cores included.
TEST(OfflineOutput, CrowdSameBytesForAnyThreadCount) {
  const std::string dir = makeTempDir("offline_out_crowd_threads");
  const auto sim = runCommand(binDir() + "/laflector-sim --scenario crowd --run 1 --duration 20 --out " + dir + "/sim", 300);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string args = "--site " + dir + "/sim/site.yaml --input " + dir + "/sim/scans.lcmlog";
  const Digests one = trackDigests(args + " --threads 1", dir, "crowd_1");
  EXPECT_GT(readFile(dir + "/crowd_1.csv").size(), 100000u) << "crowd: too few rows to compare";
  for (const char* n : {"2", "3", "5"}) {
    const Digests d = trackDigests(args + " --threads " + n, dir, std::string("crowd_") + n);
    EXPECT_EQ(d.csv, one.csv) << "crowd, --threads " << n;
    EXPECT_EQ(d.summary, one.summary) << "crowd, --threads " << n << ":\n" << readFile(dir + "/crowd_" + n + ".json");
  }
  // A real recording whose evidence grid flags static returns: the scans
  // after one of the grid's insertions must read the grid with it (a
  // segment ends there; segments cut anywhere else change its tracks).
  if (const std::string bag = laflector::testing::dataFile("ros1/stationary_populated_3.bag"); !bag.empty()) {
    const std::string real = "--site " + oneSensorSite(dir) + " --input " + bag;
    const Digests one_real = trackDigests(real + " --threads 1", dir, "populated_1");
    for (const char* n : {"2", "3"}) {
      const Digests d = trackDigests(real + " --threads " + n, dir, std::string("populated_") + n);
      EXPECT_EQ(d.csv, one_real.csv) << "stationary_populated_3, --threads " << n;
      EXPECT_EQ(d.summary, one_real.summary) << "stationary_populated_3, --threads " << n;
    }
  }
  std::filesystem::remove_all(dir);
}

// Several --input (or a folder): one output of each kind per recording,
// OUT_<name>.ext, each the same bytes as the recording tracked alone; a
// table with a row per recording; a recording that fails fails the run
// (exit 1) but not the others.
TEST(OfflineOutput, SeveralInputsGiveOneOutputEachAsIfTrackedAlone) {
  const std::string dir = makeTempDir("offline_out_batch");
  const auto sim = runCommand(binDir() + "/laflector-sim --scenario two --run 1 --duration 15 --out " + dir + "/sim", 300);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string site = dir + "/sim/site.yaml";
  // Alone, one thread.
  const Digests lcm = trackDigests("--site " + site + " --input " + dir + "/sim/scans.lcmlog --threads 1", dir, "lcm");
  const Digests bag = trackDigests("--site " + site + " --input " + dir + "/sim/scans.bag --threads 1", dir, "bag");
  // The folder: its three recordings (the empty-site one too), two at once.
  std::filesystem::create_directories(dir + "/out");
  std::filesystem::create_directories(dir + "/two");
  const auto r = runCommand(binDir() + "/laflector-tracker --site " + site + " --input " + dir + "/sim --tracks-csv " +
                                dir + "/out/tracks.csv --summary-json " + dir + "/out/summary.json --threads 2 --quiet",
                            300);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(fnv(readFile(dir + "/out/tracks_scans.lcmlog.csv")), lcm.csv);
  EXPECT_EQ(summaryDigest(dir + "/out/summary_scans.lcmlog.json"), lcm.summary);
  EXPECT_EQ(fnv(readFile(dir + "/out/tracks_scans.bag.csv")), bag.csv);
  EXPECT_EQ(summaryDigest(dir + "/out/summary_scans.bag.json"), bag.summary);
  EXPECT_NE(readFile(dir + "/out/tracks_empty_scans.csv").rfind("t,track_id,x,y,vx,vy,", 0), std::string::npos);
  EXPECT_NE(r.output.find("| scans.lcmlog | "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 of 3 recordings tracked, 2 at once"), std::string::npos) << r.output;
  // Two --input, one of them broken: the good one is written, the run fails naming the other.
  std::ofstream(dir + "/broken.lcmlog") << "not a log";
  const auto bad = runCommand(binDir() + "/laflector-tracker --site " + site + " --input " + dir +
                                  "/sim/scans.lcmlog --input " + dir + "/broken.lcmlog --tracks-csv " + dir +
                                  "/two/t.csv --quiet",
                              300);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("| broken | | | | | | | failed: "), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("1 of 2 recordings failed"), std::string::npos) << bad.output;
  EXPECT_EQ(fnv(readFile(dir + "/two/t_sim_scans.csv")), lcm.csv);
  // One recording given twice: refused before anything runs.
  const auto twice = runCommand(binDir() + "/laflector-tracker --site " + site + " --input " + dir +
                                    "/sim/scans.lcmlog --input " + dir + "/sim/scans.lcmlog --tracks-csv " + dir +
                                    "/t.csv --quiet",
                                60);
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_NE(twice.output.find("would both write outputs named 'scans.lcmlog'"), std::string::npos) << twice.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
