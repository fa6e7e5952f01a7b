// laflector-calibrate run exactly as outside tools run it, on a simulated
// recording whose site file lost its poses.

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "site/site.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

namespace fs = std::filesystem;

TEST(CalibrateApp, SimulatedLabWithoutPosesIsCalibratedToCentimetres) {
  const std::string dir = testing::makeTempDir("calibrate_app");
  const std::string bin = testing::binDir();
  auto sim = testing::runCommand(bin + "/laflector-sim --scenario multi --run 1 --duration 30 --out " + dir + "/sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const site::Site truth = site::loadSite(dir + "/sim/site.yaml");
  site::Site bare = truth;
  for (auto& s : bare.sensors) s.pose.reset();
  site::saveSite(bare, dir + "/site.yaml");

  const std::string cmd = bin + "/laflector-calibrate --site " + dir + "/site.yaml --input " + dir +
                          "/sim/scans.lcmlog --out " + dir + "/out/calibrated.yaml --report-json " + dir +
                          "/out/report.json --truth " + dir + "/sim/site.yaml";
  auto r = testing::runCommand(cmd, 300);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resid_cm"), std::string::npos) << r.output;  // the quality table
  EXPECT_NE(r.output.find("calibration error vs"), std::string::npos) << r.output;

  const site::Site cal = site::loadSite(dir + "/out/calibrated.yaml");
  ASSERT_EQ(cal.sensors.size(), truth.sensors.size());
  EXPECT_EQ(cal.zones.size(), truth.zones.size());
  EXPECT_EQ(cal.lines.size(), truth.lines.size());
  const geometry::Pose2 c0 = *cal.sensors[0].pose, t0 = *truth.sensors[0].pose;
  for (std::size_t i = 0; i < cal.sensors.size(); ++i) {
    EXPECT_EQ(cal.sensors[i].name, truth.sensors[i].name);
    EXPECT_EQ(cal.sensors[i].topic, truth.sensors[i].topic);
    EXPECT_EQ(cal.sensors[i].mount_height_m, truth.sensors[i].mount_height_m);
    ASSERT_TRUE(cal.sensors[i].pose.has_value());
    const geometry::Pose2 e = c0.inverse() * *cal.sensors[i].pose;
    const geometry::Pose2 t = t0.inverse() * *truth.sensors[i].pose;
    // Measured: 0.5 / 0.2 / 0.4 cm, <= 0.03 deg (people pairs of two legs
    // only; before: 0.9 / 0.1 / 0.5 cm, <= 0.06 deg; before the people's
    // residual scale was measured: 2.1 / 1.5 / 0.4 cm, <= 0.11 deg).
    EXPECT_LT(std::hypot(e.x - t.x, e.y - t.y), 0.01) << cal.sensors[i].name;
    EXPECT_LT(std::abs(geometry::radToDeg(geometry::wrapAngle(e.yaw - t.yaw))), 0.08) << cal.sensors[i].name;
  }
  EXPECT_TRUE(fs::exists(dir + "/out/map.png"));
  EXPECT_TRUE(fs::exists(dir + "/out/map.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/out/map.gridmap.gz"));
  EXPECT_GT(fs::file_size(dir + "/out/calibrated_overlay.png"), 1000u);
  EXPECT_EQ(cal.map, "map.yaml");
  const auto j = nlohmann::json::parse(testing::readFile(dir + "/out/report.json"));
  ASSERT_EQ(j["sensors"].size(), truth.sensors.size());
  EXPECT_TRUE(j["sensors"][0]["pinned"].get<bool>());
  EXPECT_LT(j["sensors"][1]["residual_rms_m"].get<double>(), 0.03);
}

TEST(CalibrateApp, MissingSensorIsAnErrorNamingIt) {
  const std::string dir = testing::makeTempDir("calibrate_app_err");
  const std::string bin = testing::binDir();
  auto sim = testing::runCommand(bin + "/laflector-sim --scenario single --run 1 --duration 3 --out " + dir + "/sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  site::Site s = site::loadSite(dir + "/sim/site.yaml");
  site::SensorConfig extra = s.sensors[0];
  extra.name = "ghost";
  extra.topic = "/ghost/scan";
  extra.channel = "SCAN_ghost";
  s.sensors.push_back(extra);
  site::saveSite(s, dir + "/site.yaml");
  auto r = testing::runCommand(bin + "/laflector-calibrate --site " + dir + "/site.yaml --input " + dir +
                               "/sim/scans.lcmlog --out " + dir + "/cal.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("laflector-calibrate: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ghost"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/cal.yaml"));
}

}  // namespace
}  // namespace laflector
