#include "site/site.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "testing/test_util.h"

namespace laflector::site {
namespace {

TEST(SiteTest, AcceptsTheMinimalOutsideForm) {
  const Site s = parseSite(R"(
sensors:
  - name: lidar_a                          # unique, [a-z0-9_]+
    topic: /lidar_a/scan                   # topic in ROS recordings
    pose: {x: 1.0, y: 2.0, yaw_deg: 30.0}  # in the site frame
  - name: lidar_b
)", "mem.yaml");
  ASSERT_EQ(s.sensors.size(), 2u);
  EXPECT_EQ(s.sensors[0].channel, "SCAN_lidar_a");
  ASSERT_TRUE(s.sensors[0].pose.has_value());
  EXPECT_DOUBLE_EQ(s.sensors[0].pose->x, 1.0);
  EXPECT_NEAR(s.sensors[0].pose->yaw, geometry::degToRad(30.0), 1e-12);
  EXPECT_EQ(s.sensors[1].topic, "/lidar_b/scan");
  EXPECT_FALSE(s.sensors[1].pose.has_value());
  EXPECT_FALSE(s.allPosesKnown());
  EXPECT_EQ(s.findByTopic("lidar_a/scan"), &s.sensors[0]);
  EXPECT_EQ(s.findByChannel("SCAN_lidar_b"), &s.sensors[1]);
}

TEST(SiteTest, UnknownKeyNamesKeyAndFile) {
  try {
    parseSite("sensors:\n  - name: a\n    poze: {x: 1, y: 2}\n", "site_x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("poze"), std::string::npos) << w;
    EXPECT_NE(w.find("site_x.yaml"), std::string::npos) << w;
  }
}

TEST(SiteTest, RejectsBadNamesAndDuplicates) {
  EXPECT_THROW(parseSite("sensors:\n  - name: Bad-Name\n", "s.yaml"), ConfigError);
  EXPECT_THROW(parseSite("sensors:\n  - name: a\n  - name: a\n", "s.yaml"), ConfigError);
  EXPECT_THROW(parseSite("sensors: []\n", "s.yaml"), ConfigError);
  EXPECT_THROW(parseSite("sensors:\n  - name: a\n    pose: {x: 1}\n", "s.yaml"), ConfigError);
}

TEST(SiteTest, SaveLoadRoundTripWithZonesAndLines) {
  Site s = parseSite(R"(
name: hall
sensors:
  - name: a
    pose: {x: 0.5, y: -1.25, yaw_deg: -90}
zones:
  - name: stand
    polygon: [[0, 0], [2, 0], [2, 2]]
lines:
  - name: door
    a: [0, 0]
    b: [0, 1]
)", "mem.yaml");
  const std::string dir = testing::makeTempDir();
  saveSite(s, dir + "/site.yaml");
  const Site r = loadSite(dir + "/site.yaml");
  EXPECT_EQ(r.name, "hall");
  ASSERT_EQ(r.sensors.size(), 1u);
  EXPECT_NEAR(r.sensors[0].pose->y, -1.25, 1e-9);
  EXPECT_NEAR(r.sensors[0].pose->yaw, -geometry::kPi / 2, 1e-9);
  ASSERT_EQ(r.zones.size(), 1u);
  EXPECT_EQ(r.zones[0].polygon.size(), 3u);
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_DOUBLE_EQ(r.lines[0].b.y(), 1.0);
}

TEST(SiteTest, SensorNameFromTopic) {
  EXPECT_EQ(sensorNameFromTopic("/front/scan"), "front_scan");
  EXPECT_EQ(sensorNameFromTopic("back_laser_link"), "back_laser_link");
  EXPECT_EQ(sensorNameFromTopic("/RAWLASER1"), "rawlaser1");
  EXPECT_EQ(sensorNameFromTopic("/scan/"), "scan");
}

}  // namespace
}  // namespace laflector::site

namespace laflector::site {
namespace {

/// The ConfigError of parsing `yaml` as "bad_site.yaml", or "" when it parses.
std::string errorOf(const std::string& yaml) {
  try {
    parseSite(yaml, "bad_site.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SiteValidation, NonFinitePosesAreErrorsNamingKeyAndFile) {
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"sensors:\n  - name: a\n    pose: {x: .nan, y: 0}\n", "'x'"},
           {"sensors:\n  - name: a\n    pose: {x: 0, y: .inf}\n", "'y'"},
           {"sensors:\n  - name: a\n    pose: {x: 0, y: 0, yaw_deg: -.inf}\n", "'yaw_deg'"},
           {"sensors:\n  - name: a\n    pose: {x: 0, y: 0, yaw: .NaN}\n", "'yaw'"},
           {"sensors:\n  - name: a\n    mount_height_m: .nan\n", "'mount_height_m'"},
       }) {
    const std::string w = errorOf(yaml);
    EXPECT_NE(w.find("bad_site.yaml"), std::string::npos) << yaml << " -> " << w;
    EXPECT_NE(w.find(key), std::string::npos) << yaml << " -> " << w;
    EXPECT_NE(w.find("finite"), std::string::npos) << yaml << " -> " << w;
  }
  EXPECT_NE(errorOf("sensors:\n  - name: a\nzones:\n  - {name: z, polygon: [[0, 0], [1, .nan], [1, 1]]}\n").find("finite"),
            std::string::npos);
  EXPECT_NE(errorOf("sensors:\n  - name: a\nlines:\n  - {name: l, a: [.inf, 0], b: [1, 1]}\n").find("finite"),
            std::string::npos);
  EXPECT_NE(errorOf("sensors:\n  - name: a\n    mount_height_m: -0.2\n").find("'mount_height_m'"), std::string::npos);
  EXPECT_EQ(errorOf("sensors:\n  - name: a\n    pose: {x: 1e300, y: -2, yaw_deg: 720}\n"), "");  // finite is fine
}

TEST(SiteValidation, DuplicatesAreErrorsNamingBothEntries) {
  const std::string topic = errorOf("sensors:\n  - {name: a, topic: /scan}\n  - {name: b, topic: scan}\n");
  EXPECT_NE(topic.find("bad_site.yaml: sensors[1]: key 'topic' ('scan') is used twice (also sensors[0])"),
            std::string::npos)
      << topic;
  const std::string name = errorOf("sensors:\n  - name: a\n  - name: a\n");
  EXPECT_NE(name.find("sensors[1]: key 'name' ('a') is used twice (also sensors[0])"), std::string::npos) << name;
  const std::string channel = errorOf("sensors:\n  - {name: a, channel: SCAN_x}\n  - {name: b, channel: SCAN_x}\n");
  EXPECT_NE(channel.find("key 'channel' ('SCAN_x')"), std::string::npos) << channel;
  const std::string zone = errorOf(
      "sensors:\n  - name: a\nzones:\n  - {name: z, polygon: [[0, 0], [1, 0], [1, 1]]}\n"
      "  - {name: z, polygon: [[0, 0], [2, 0], [2, 2]]}\n");
  EXPECT_NE(zone.find("zones[1]: key 'name' ('z')"), std::string::npos) << zone;
  const std::string line =
      errorOf("sensors:\n  - name: a\nlines:\n  - {name: l, a: [0, 0], b: [1, 0]}\n  - {name: l, a: [0, 1], b: [1, 1]}\n");
  EXPECT_NE(line.find("lines[1]: key 'name' ('l')"), std::string::npos) << line;
  EXPECT_NE(errorOf("sensors:\n  - name: a\nlines:\n  - {name: l, a: [1, 1], b: [1, 1]}\n").find("same point"),
            std::string::npos);
  EXPECT_NE(errorOf("sensors:\n  - {name: a, topic: ''}\n").find("'topic'"), std::string::npos);
  // Distinct topics are fine.
  EXPECT_EQ(errorOf("sensors:\n  - {name: a, topic: /a/scan}\n  - {name: b, topic: /b/scan}\n"), "");
}

TEST(SiteValidation, LoadSiteNamesTheFile) {
  const std::string dir = testing::makeTempDir("site_validation");
  const std::string path = dir + "/nan_pose.yaml";
  std::ofstream(path) << "sensors:\n  - name: a\n    pose: {x: .nan, y: 0, yaw_deg: 0}\n";
  try {
    loadSite(path);
    FAIL() << "a NaN pose was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": sensors[0]: pose: key 'x' must be a finite number"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(SiteTest, ReferenceFolderIsResolvedAgainstTheSiteFileAndSaved) {
  const std::string dir = testing::makeTempDir("site_reference");
  std::ofstream(dir + "/site.yaml") << "reference: empty_site\nsensors:\n  - name: a\n";
  const Site s = loadSite(dir + "/site.yaml");
  EXPECT_EQ(s.reference, "empty_site");
  EXPECT_EQ(referenceDir(s), (std::filesystem::path(dir) / "empty_site").string());
  saveSite(s, dir + "/again.yaml");
  EXPECT_EQ(loadSite(dir + "/again.yaml").reference, "empty_site");
  Site absolute = s;
  absolute.reference = "/data/ref";
  EXPECT_EQ(referenceDir(absolute), "/data/ref");
  Site none = s;
  none.reference.clear();
  EXPECT_EQ(referenceDir(none), "");
  EXPECT_EQ(siteToYaml(none).find("reference"), std::string::npos);
}

TEST(SitePlatform, EmptyPlatformIsValidAndStaticSitesHaveNone) {
  const Site still = parseSite("sensors:\n  - name: a\n", "still.yaml");
  EXPECT_FALSE(still.hasPlatform());
  for (const char* form : {"platform: {}\n", "platform:\n"}) {
    const Site s = parseSite(std::string(form) + "sensors:\n  - name: a\n    pose: {x: 0.2, y: 0, yaw_deg: 0}\n",
                             "robot.yaml");
    ASSERT_TRUE(s.hasPlatform()) << form;
    EXPECT_TRUE(s.platform->odometry.empty());
    EXPECT_EQ(s.platform->odom_frame, "odom");
    EXPECT_FALSE(s.platform->initial_pose);
    EXPECT_NE(siteToYaml(s).find("platform: {}"), std::string::npos);
  }
}

TEST(SitePlatform, KeysRoundTripAndTyposAreErrors) {
  const Site s = parseSite(R"(
platform:
  odometry: /odom
  base_frame: base_footprint
  initial_pose: {x: 1.5, y: -2, yaw_deg: 90}
sensors:
  - name: front
    pose: {x: 0.3, y: 0, yaw_deg: 0}
)", "robot.yaml");
  ASSERT_TRUE(s.hasPlatform());
  EXPECT_EQ(s.platform->odometry, "/odom");
  EXPECT_EQ(s.platform->base_frame, "base_footprint");
  ASSERT_TRUE(s.platform->initial_pose);
  EXPECT_DOUBLE_EQ(s.platform->initial_pose->x, 1.5);
  EXPECT_NEAR(s.platform->initial_pose->yaw, geometry::kPi / 2, 1e-12);
  const Site back = parseSite(siteToYaml(s), "back.yaml");
  ASSERT_TRUE(back.hasPlatform());
  EXPECT_EQ(back.platform->odometry, "/odom");
  EXPECT_EQ(back.platform->base_frame, "base_footprint");
  EXPECT_NEAR(back.platform->initial_pose->yaw, geometry::kPi / 2, 1e-12);

  auto error = [](const std::string& yaml) {
    try {
      parseSite(yaml, "robot.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(parseSite("platform: {ego_motion: scan_matching}\nsensors:\n  - name: a\n", "r.yaml").platform->ego_motion,
            EgoMotion::kScanMatching);
  EXPECT_EQ(s.platform->ego_motion, EgoMotion::kOdometry);  // the default with odometry
  const Site sm = parseSite("platform: {odometry: /odom, ego_motion: map}\nmap: m.yaml\nsensors:\n  - name: a\n", "r.yaml");
  EXPECT_EQ(parseSite(siteToYaml(sm), "b.yaml").platform->ego_motion, EgoMotion::kMap);
  EXPECT_NE(error("platform: {ego_motion: odometry}\nsensors:\n  - name: a\n").find("needs key 'odometry'"),
            std::string::npos);
  EXPECT_NE(error("platform: {ego_motion: slam}\nsensors:\n  - name: a\n").find("ego_motion must be"), std::string::npos);
  const std::string typo = error("platform: {odometyr: /odom}\nsensors:\n  - name: a\n");
  EXPECT_NE(typo.find("odometyr"), std::string::npos) << typo;
  EXPECT_NE(typo.find("robot.yaml"), std::string::npos) << typo;
  EXPECT_NE(error("platform: [1, 2]\nsensors:\n  - name: a\n").find("platform"), std::string::npos);
  EXPECT_NE(error("platform: {initial_pose: {x: .nan, y: 0}}\nsensors:\n  - name: a\n").find("finite"),
            std::string::npos);
}

}  // namespace
}  // namespace laflector::site
