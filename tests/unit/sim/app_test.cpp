// laflector-sim as a user runs it: files, LCM log contents, determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/ground_truth_t.hpp>
#include <laflector_lcm/scan_t.hpp>

#include "sensors/lcm_scan_codec.h"
#include "sensors/scan_source.h"
#include "site/site.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

std::string sim(const std::string& args, const std::string& dir) {
  const auto r = testing::runCommand(testing::binDir() + "/laflector-sim " + args + " --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output;
}

TEST(SimApp, WritesLcmLogGroundTruthSiteDeterministically) {
  const std::string base = testing::makeTempDir("sim_app");
  sim("--scenario crossing --run 3", base + "/a");
  sim("--scenario crossing --run 3", base + "/b");
  sim("--scenario crossing --run 3 --seed 5", base + "/c");
  std::vector<std::string> files = {"scans.lcmlog", "gt_tracks.csv", "site.yaml", "world.yaml", "empty_scans.lcmlog"};
#ifdef LAFLECTOR_SIM_HAVE_BAG
  files.push_back("scans.bag");
#endif
  for (const auto& f : files) {
    const std::string a = testing::readFile(base + "/a/" + f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, testing::readFile(base + "/b/" + f)) << f << " differs between identical runs";
  }
  EXPECT_NE(testing::readFile(base + "/a/scans.lcmlog"), testing::readFile(base + "/c/scans.lcmlog"));
  EXPECT_NE(testing::readFile(base + "/a/gt_tracks.csv"), testing::readFile(base + "/c/gt_tracks.csv"));

  const site::Site site = site::loadSite(base + "/a/site.yaml");
  ASSERT_EQ(site.sensors.size(), 2u);
  EXPECT_FALSE(site.zones.empty());
  EXPECT_FALSE(site.lines.empty());

  // The log: every scan on SCAN_<name> with event time = utime, GROUND_TRUTH at 15 Hz.
  lcm::LogFile log(base + "/a/scans.lcmlog", "r");
  ASSERT_TRUE(log.good());
  std::map<std::string, int> n;
  int64_t last = 0, gt_people = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    n[ev->channel]++;
    EXPECT_GE(ev->timestamp, last);
    last = ev->timestamp;
    if (ev->channel == "GROUND_TRUTH") {
      laflector_lcm::ground_truth_t g;
      ASSERT_EQ(g.decode(ev->data, 0, ev->datalen), ev->datalen);
      EXPECT_EQ(g.utime, ev->timestamp);
      gt_people += g.npeople;
    } else {
      laflector_lcm::scan_t m;
      ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
      sensors::Scan s;
      std::string err;
      ASSERT_TRUE(sensors::fromLcm(m, ev->channel, s, err)) << err;
      EXPECT_EQ(m.utime, ev->timestamp);
      ASSERT_TRUE(site.findByChannel(ev->channel)) << ev->channel;
      EXPECT_EQ(site.findByChannel(ev->channel)->name, m.sensor);
    }
  }
  EXPECT_EQ(n["SCAN_room_west"], 150);  // 15 s at 10 Hz
  EXPECT_EQ(n["SCAN_room_east"], 225);  // 15 s at 15 Hz
  EXPECT_EQ(n["GROUND_TRUTH"], 225);
  EXPECT_EQ(gt_people, 450);

  // gt_tracks.csv: header, one row per person per frame, t on the scan clock.
  std::istringstream csv(testing::readFile(base + "/a/gt_tracks.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,person_id,x,y", 0), 0u);
  int rows = 0;
  double t0 = 0;
  while (std::getline(csv, line)) {
    if (rows++ == 0) t0 = std::stod(line.substr(0, line.find(',')));
  }
  EXPECT_EQ(rows, 450);
  EXPECT_NEAR(t0, 1700000000.0, 1e-6);
}

#ifdef LAFLECTOR_SIM_HAVE_BAG
TEST(SimApp, BagHoldsTheSameScansAsTheLcmLog) {
  const std::string dir = testing::makeTempDir("sim_bag");
  sim("--scenario faults --run 1 --duration 12", dir);
  const site::Site site = site::loadSite(dir + "/site.yaml");
  const std::vector<sensors::Scan> from_log = sensors::readAllScans(dir + "/scans.lcmlog");
  std::vector<sensors::Scan> from_bag;
  {
    auto src = sensors::openRecording(dir + "/scans.bag");
    EXPECT_EQ(src->describe().find("ROS 1"), 0u) << src->describe();
    from_bag = sensors::readAllScans(*src);
    EXPECT_EQ(src->skips().total(), 0);
  }
  ASSERT_EQ(from_bag.size(), from_log.size());
  ASSERT_GT(from_bag.size(), 200u);
  // Same scans by (sensor, stamp): the bag is in record-time order, the log in stamp order.
  std::map<std::pair<std::string, int64_t>, const sensors::Scan*> log_by_key;
  for (const auto& l : from_log) log_by_key[{site.findByChannel(l.topic)->name, l.stamp_ns / 1000}] = &l;
  std::map<std::string, int> per_topic;
  for (const auto& b : from_bag) {
    const auto* cfg = site.findByTopic(b.topic);
    ASSERT_TRUE(cfg) << b.topic;
    per_topic[cfg->name]++;
    const auto it = log_by_key.find({cfg->name, b.stamp_ns / 1000});
    ASSERT_NE(it, log_by_key.end()) << cfg->name << " " << b.stamp_ns;
    const sensors::Scan& l = *it->second;
    ASSERT_EQ(b.size(), l.size());
    EXPECT_EQ(b.angle_increment_rad, l.angle_increment_rad);
    EXPECT_EQ(b.angle_min_rad, l.angle_min_rad);
    for (std::size_t k = 0; k < b.size(); ++k) {
      const float x = b.ranges_m[k], y = l.ranges_m[k];
      ASSERT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << cfg->name << " beam " << k;
    }
  }
  EXPECT_EQ(per_topic["room_east"], 180);  // 12 s at 15 Hz
  EXPECT_GT(per_topic["room_west"], 40);   // 10 Hz, minus the stop once it starts
}
#endif

TEST(SimApp, BadArgumentsFailWithOneLine) {
  const std::string dir = testing::makeTempDir("sim_bad");
  const auto r = testing::runCommand(testing::binDir() + "/laflector-sim --scenario nope --out " + dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("laflector-sim: unknown scenario 'nope'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("closepass"), std::string::npos) << r.output;
}

TEST(SimApp, TrajectoriesFromACsvAndClearErrors) {
  const std::string dir = testing::makeTempDir("sim_traj");
  {
    std::ofstream f(dir + "/walk.csv");
    f << "person_id,t,y,x\n";
    for (int k = 0; k <= 20; ++k) f << "1," << 0.5 * k << ",2," << 0.5 * k << "\n" << "2," << 0.5 * k << ",4,1\n";
  }
  const std::string out = sim("--trajectories " + dir + "/walk.csv --sensors 2 --seed 4", dir + "/a");
  EXPECT_NE(out.find("window 0.000,10.000 s (densest, 2.00 people at once on average), 2 people, 2 sensors, 300 scans, "
                     "300 GT rows"),
            std::string::npos)
      << out;
  for (const char* f : {"scans.lcmlog", "empty_scans.lcmlog", "gt_tracks.csv", "site.yaml", "world.yaml"})
    EXPECT_FALSE(testing::readFile(dir + "/a/" + f).empty()) << f;
  EXPECT_EQ(site::loadSite(dir + "/a/site.yaml").sensors.size(), 2u);
  // The empty-site recording: 10 s, both sensors, no ground truth, before the scene.
  lcm::LogFile log(dir + "/a/empty_scans.lcmlog", "r");
  ASSERT_TRUE(log.good());
  int scans = 0, gt = 0;
  int64_t last = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    (ev->channel == "GROUND_TRUTH" ? gt : scans)++;
    last = ev->timestamp;
  }
  EXPECT_EQ(scans, 300);
  EXPECT_EQ(gt, 0);
  EXPECT_LT(last, 1700000000LL * 1000000);

  auto fails = [&](const std::string& args, const std::string& message) {
    const auto r = testing::runCommand(testing::binDir() + "/laflector-sim " + args + " --out " + dir + "/bad");
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
  };
  fails("--trajectories " + dir + "/walk.csv --window 20,5", "nobody is present in it");
  fails("--trajectories " + dir + "/walk.csv --window 5", "expected START,DUR");
  fails("--trajectories " + dir + "/walk.csv --sensors 9", "--sensors");
  fails("--trajectories " + dir + "/missing.csv", "cannot open the trajectory file");
  fails("--scenario single --trajectories " + dir + "/walk.csv", "excludes");
  fails("--window 1,2", "--trajectories");
  {
    std::ofstream(dir + "/bad.csv") << "t,person_id,x,y,z\n0,1,0,0,0\n";
  }
  fails("--trajectories " + dir + "/bad.csv", "unknown column 'z'");
}

}  // namespace
}  // namespace laflector
