// Every app that reads a recording for a site gives the recording's scans to the site's sensors
// by one rule (sensors::SiteResolver): the same site is accepted, and the same topic used, by
// laflector-tracker, -view, -calibrate, -map and -import; a bad site is the same clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mapping/background_model.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

using testing::runCommand;

/// A built-in two-LiDAR recording (laflector-sim `single`, 10 s): /room_west/scan has 100 scans
/// of 720 beams, /room_east/scan 150 scans of 811 beams.
class SameSite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::makeTempDir("same_site"));
    const auto r = runCommand(testing::binDir() + "/laflector-sim --scenario single --run 1 --duration 10 --out " +
                              *dir_ + "/sim");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // Outside tools write minimal site files: one sensor, no topic, no pose.
    std::ofstream(*dir_ + "/one.yaml") << "sensors:\n  - name: lidar\n";
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string bin(const std::string& app) { return testing::binDir() + "/laflector-" + app; }
  static std::string d() { return *dir_; }
  static std::string bag() { return *dir_ + "/sim/scans.bag"; }

  /// The beams of the background an app learnt for sensor `lidar` (which topic it took).
  static std::size_t beamsOf(const std::string& background_yaml) {
    return mapping::BackgroundModel::load(background_yaml).beams();
  }

  /// Runs every app with `site` and `extra` flags; returns the topic each one took, by beam count.
  void expectEveryAppTakes(const std::string& site, const std::string& extra, std::size_t beams, int scans,
                           const std::string& tag) {
    const std::string o = d() + "/" + tag;
    std::filesystem::create_directories(o);
    const std::string in = " --site " + site + " --input " + bag() + extra;
    auto tr = runCommand(bin("tracker") + in + " --quiet --tracks-csv " + o + "/t.csv --summary-json " + o + "/s.json");
    ASSERT_EQ(tr.exit_code, 0) << tr.output;
    EXPECT_NE(testing::readFile(o + "/s.json").find("\"scans\": " + std::to_string(scans)), std::string::npos)
        << testing::readFile(o + "/s.json");
    auto mp = runCommand(bin("map") + in + " --quiet --out " + o + "/map");
    ASSERT_EQ(mp.exit_code, 0) << mp.output;
    EXPECT_NE(mp.output.find("lidar: " + std::to_string(scans) + " scans, " + std::to_string(beams) + " beams"),
              std::string::npos)
        << mp.output;
    auto ca = runCommand(bin("calibrate") + in + " --out " + o + "/cal/site.yaml");
    ASSERT_EQ(ca.exit_code, 0) << ca.output;  // refused before: "no scans for sensor 'lidar'"
    EXPECT_EQ(beamsOf(o + "/cal/background_lidar.yaml"), beams);
    auto im = runCommand(bin("import") + in + " --quiet --out " + o + "/x.lcmlog");
    ASSERT_EQ(im.exit_code, 0) << im.output;
    EXPECT_NE(im.output.find("total: " + std::to_string(scans) + " scans written"), std::string::npos) << im.output;
    auto vw = runCommand(bin("view") + in + " --snapshot " + o + "/v.png --save-tracks " + o + "/v.csv");
    ASSERT_EQ(vw.exit_code, 0) << vw.output;  // refused before: "no scan topic of the recording matches"
    // The viewer tracked the one walker from that sensor's scans, as the tracker did.
    const std::string vtracks = testing::readFile(o + "/v.csv");
    EXPECT_GT(std::count(vtracks.begin(), vtracks.end(), '\n'), 50) << vtracks.substr(0, 200);
  }

  static std::string* dir_;
};
std::string* SameSite::dir_ = nullptr;

TEST_F(SameSite, OneSensorSiteTakesTheTopicWithMostScansInEveryApp) {
  expectEveryAppTakes(d() + "/one.yaml", "", 811, 150, "most");
}

TEST_F(SameSite, TopicOptionPicksTheTopicInEveryApp) {
  expectEveryAppTakes(d() + "/one.yaml", " --topic /room_west/scan", 720, 100, "west");
  expectEveryAppTakes(d() + "/one.yaml", " --topic room_east/scan", 811, 150, "east");  // leading '/' optional
}

/// The command line of `app` on the recording with `site`, writing under `out`.
std::string command(const std::string& app, const std::string& site, const std::string& bag, const std::string& out,
                    const std::string& extra) {
  const std::string b = testing::binDir() + "/laflector-" + app + " --site " + site;
  if (app == "report") return b + " --tracks " + out + "_none.csv --out " + out;
  const std::string in = " --input " + bag + extra;
  if (app == "tracker") return b + in + " --tracks-csv " + out + ".csv";
  if (app == "view") return b + in + " --snapshot " + out + ".png";
  if (app == "map") return b + in + " --out " + out;
  if (app == "calibrate") return b + in + " --out " + out + "/site.yaml";
  return b + in + " --out " + out + ".lcmlog";  // import
}

TEST_F(SameSite, UnknownTopicIsTheSameErrorInEveryApp) {
  for (const std::string app : {"tracker", "map", "calibrate", "import", "view"}) {
    const auto r = runCommand(command(app, d() + "/one.yaml", bag(), d() + "/nope_" + app, " --topic /nope"));
    EXPECT_EQ(r.exit_code, 1) << app << ": " << r.output;
    EXPECT_NE(r.output.find("/nope"), std::string::npos) << app << ": " << r.output;
    EXPECT_NE(r.output.find("/room_west/scan"), std::string::npos) << app << ": " << r.output;  // what there is
  }
}

TEST_F(SameSite, NonFinitePoseIsTheSameErrorInEveryApp) {
  const std::string site = d() + "/nan.yaml";
  std::ofstream(site) << "sensors:\n  - name: lidar\n    pose: {x: .nan, y: 0, yaw_deg: 0}\n";
  for (const std::string app : {"tracker", "map", "calibrate", "import", "view", "report"}) {
    const auto r = runCommand(command(app, site, bag(), d() + "/nan_" + app, ""));
    EXPECT_EQ(r.exit_code, 1) << app << ": " << r.output;
    EXPECT_NE(r.output.find(site + ": sensors[0]: pose: key 'x' must be a finite number"), std::string::npos)
        << app << ": " << r.output;
  }
}

}  // namespace
}  // namespace laflector
