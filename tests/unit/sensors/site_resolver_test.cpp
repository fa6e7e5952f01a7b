// The one rule every app uses to give a recording's scans to a site's sensors.
#include "sensors/site_resolver.h"

#include <gtest/gtest.h>

namespace laflector::sensors {
namespace {

Scan scanOn(const std::string& topic) {
  Scan s;
  s.topic = topic;
  s.sensor = site::sensorNameFromTopic(topic);
  return s;
}

std::vector<TopicInfo> topics(std::vector<std::pair<std::string, int64_t>> t) {
  std::vector<TopicInfo> out;
  for (auto& [name, n] : t) out.push_back({name, "sensor_msgs/LaserScan", n});
  return out;
}

const site::Site kTwo = site::parseSite(
    "sensors:\n  - {name: front, topic: /front/scan}\n  - {name: back, topic: b_topic, channel: SCAN_rear}\n",
    "two.yaml");
const site::Site kOne = site::parseSite("sensors:\n  - name: lidar\n", "one.yaml");

TEST(SiteResolver, MatchesByTopicThenNameThenChannel) {
  EXPECT_EQ(matchSiteSensor(kTwo, "front/scan", ""), 0);   // leading slash optional
  EXPECT_EQ(matchSiteSensor(kTwo, "/b_topic", ""), 1);
  EXPECT_EQ(matchSiteSensor(kTwo, "/other", "back"), 1);  // by sensor name
  EXPECT_EQ(matchSiteSensor(kTwo, "SCAN_rear", ""), 1);   // LCM log: topic = channel
  EXPECT_EQ(matchSiteSensor(kTwo, "SCAN_front", "scan_front"), 0);  // the default channel
  EXPECT_EQ(matchSiteSensor(kTwo, "/scan", "scan"), -1);
  SiteResolver r(kTwo, topics({{"/front/scan", 10}, {"/scan", 50}}));
  EXPECT_EQ(r.sensorFor(scanOn("/front/scan")), 0);
  EXPECT_EQ(r.sensorFor(scanOn("/scan")), -1);  // several sensors: no guessing
  EXPECT_EQ(r.aliasTopic(), "");
  EXPECT_EQ(r.describeTopics(), "/front/scan (10 scans), /scan (50 scans)");
}

TEST(SiteResolver, OneSensorSiteTakesTheRecordingsTopicWhateverItIsCalled) {
  SiteResolver one(kOne, topics({{"/base_scan", 7}}));
  EXPECT_EQ(one.sensorFor(scanOn("/base_scan")), 0);
  EXPECT_EQ(one.aliasTopic(), "/base_scan");
  EXPECT_EQ(one.note(), "");  // only one topic: nothing to say
  // Several topics: the one with the most messages, named in the note; the others are not its.
  SiteResolver many(kOne, topics({{"/a", 5}, {"/b", 90}, {"/c", 90}}));
  EXPECT_EQ(many.sensorFor(scanOn("/b")), 0);
  EXPECT_EQ(many.sensorFor(scanOn("/a")), -1);
  EXPECT_EQ(many.sensorFor(scanOn("/c")), -1);  // a tie goes to the first listed
  EXPECT_EQ(many.note(), "sensor 'lidar' takes topic /b (of 3 scan topics)");
  // A topic matching the sensor wins, even with fewer messages.
  SiteResolver match(kOne, topics({{"/lidar/scan", 5}, {"/b", 90}}));
  EXPECT_EQ(match.sensorFor(scanOn("/lidar/scan")), 0);
  EXPECT_EQ(match.sensorFor(scanOn("/b")), -1);
  EXPECT_EQ(match.aliasTopic(), "");
}

TEST(SiteResolver, TopicOptionNarrowsTheRecordingFirst) {
  SiteResolver r(kOne, topics({{"/a", 5}, {"/b", 90}}), {"a"});
  EXPECT_EQ(r.sensorFor(scanOn("/a")), 0);
  EXPECT_EQ(r.sensorFor(scanOn("/b")), -1);
  EXPECT_EQ(r.note(), "");
  EXPECT_EQ(r.describeTopics(), "/a (5 scans)");
}

TEST(SiteResolver, TopicsUnknownBeforeReadingTakeTheFirstUnmatchedScan) {
  SiteResolver r(kOne, {});
  EXPECT_EQ(r.sensorFor(scanOn("SCAN_x")), 0);
  EXPECT_EQ(r.sensorFor(scanOn("SCAN_y")), -1);
  EXPECT_EQ(r.sensorFor(scanOn("SCAN_x")), 0);
  EXPECT_EQ(r.aliasTopic(), "SCAN_x");
  // The first scan matches the sensor: no other topic is ever its.
  SiteResolver m(kOne, {});
  EXPECT_EQ(m.sensorFor(scanOn("/lidar/scan")), 0);
  EXPECT_EQ(m.sensorFor(scanOn("/other")), -1);
  EXPECT_EQ(m.aliasTopic(), "");
}

}  // namespace
}  // namespace laflector::sensors
