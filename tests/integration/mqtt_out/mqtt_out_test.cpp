// laflector-report --lcm-url URL --mqtt mqtt://127.0.0.1:PORT/PREFIX against
// a real mosquitto restarted mid-run: every TRACKS update arrives on
// PREFIX/<site>/tracks (and zones), none lost, none kept twice after
// de-duplication by (run, seq), each with the content of its TRACKS message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "laflector_lcm/track_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "mosquitto_server.h"
#include "mqtt/mqtt_sink.h"
#include "testing/process.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

using namespace std::chrono_literals;

laflector_lcm::tracks_t tracksMessage(int k) {
  laflector_lcm::tracks_t m{};
  m.utime = 1'000'000'000 + k * 66'667;
  m.update_seq = k;
  for (int id : {1, 2}) {
    laflector_lcm::track_t t{};
    t.id = id;
    // Track 2 is hidden behind furniture from update 50 on: still a person, said so.
    t.state = id == 2 && k >= 50 ? laflector_lcm::track_t::STATE_OCCLUDED : laflector_lcm::track_t::STATE_CONFIRMED;
    t.x = id == 1 ? 0.5 + 0.01 * k : 3.0;  // track 1 walks into the zone x > 1
    t.y = id == 1 ? 1.0 : 2.0;
    t.vx = id == 1 ? 0.15 : 0.0;
    t.vy = 0.0;
    m.tracks.push_back(t);
  }
  m.ntracks = static_cast<int32_t>(m.tracks.size());
  return m;
}

TEST(MqttOutTest, EveryUpdateArrivesOnceAcrossABrokerRestart) {
  if (mqtt_test::mosquittoBinary().empty()) GTEST_SKIP() << "mosquitto not installed (apt-get install mosquitto)";
  const std::string dir = testing::makeTempDir("mqtt_out");
  const std::string site = dir + "/shop.yaml";
  std::ofstream(site) << "name: shop\nsensors:\n  - name: a\n    pose: {x: 0, y: 0, yaw_deg: 0}\n"
                      << "zones:\n  - name: east\n    polygon: [[1.005, 0], [5, 0], [5, 4], [1.005, 4]]\n";
  mqtt_test::MosquittoServer broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  mqtt_test::Subscriber sub(broker.port(), "mqtt_out/shop/#", "mqtt-out-sub-" + std::to_string(getpid()));
  const std::string url = "udpm://239.255.76.67:" + std::to_string(7000 + (getpid() + 733) % 2000) + "?ttl=0";
  constexpr int kN = 150;  // 10 s at 15 Hz
  testing::BackgroundProcess report("exec " + testing::binDir() + "/laflector-report --site " + site + " --lcm-url '" +
                                        url + "' --mqtt mqtt://127.0.0.1:" + std::to_string(broker.port()) +
                                        "/mqtt_out --max-messages " + std::to_string(kN) + " --duration 60",
                                    dir + "/report.log");
  // The first status message says the reporter is in its loop (subscribed to TRACKS).
  auto count = [&](const std::string& topic) {
    int n = 0;
    for (const auto& m : sub.messages()) n += m.topic == topic;
    return n;
  };
  for (int i = 0; i < 500 && count("mqtt_out/shop/status") == 0; ++i) std::this_thread::sleep_for(20ms);
  ASSERT_GT(count("mqtt_out/shop/status"), 0) << report.output();
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  const auto t0 = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point went_down, came_up;
  for (int k = 0; k < kN; ++k) {
    std::this_thread::sleep_until(t0 + k * 66'667us);
    if (k == 50) {
      went_down = std::chrono::steady_clock::now();
      broker.stop();
    }
    if (k == 65) {  // 1 s later
      ASSERT_TRUE(broker.start()) << broker.log();
      came_up = std::chrono::steady_clock::now();
    }
    const auto m = tracksMessage(k);
    ASSERT_EQ(lcm.publish("TRACKS", &m), 0);
  }
  ASSERT_EQ(report.wait(30.0), 0) << report.output();
  const std::string log = report.output();
  EXPECT_NE(log.find("live: " + std::to_string(kN) + " TRACKS messages"), std::string::npos) << log;
  EXPECT_NE(log.find("pending 0, dropped 0 (queue full), reconnects 1"), std::string::npos) << log;

  // Everything the broker holds for the subscriber's session arrives.
  std::map<std::string, std::map<int64_t, nlohmann::json>> by_topic;  // topic -> seq -> payload
  mqtt::SequenceDedup dedup;
  int raw = 0;
  for (int i = 0; i < 300; ++i) {
    by_topic.clear();
    dedup = mqtt::SequenceDedup();
    raw = 0;
    for (const auto& m : sub.messages()) {
      const auto j = nlohmann::json::parse(m.payload);
      ++raw;
      if (!j.contains("seq")) continue;  // the broker's will has none
      if (dedup.accept(m.topic, j["run"].get<int64_t>(), j["seq"].get<int64_t>()))
        by_topic[m.topic][j["seq"].get<int64_t>()] = j;
    }
    if (by_topic["mqtt_out/shop/tracks"].size() == kN && by_topic["mqtt_out/shop/zones"].size() == kN) break;
    std::this_thread::sleep_for(20ms);
  }
  const auto& tracks = by_topic["mqtt_out/shop/tracks"];
  const auto& zones = by_topic["mqtt_out/shop/zones"];
  ASSERT_EQ(tracks.size(), static_cast<std::size_t>(kN));
  ASSERT_EQ(zones.size(), static_cast<std::size_t>(kN));
  EXPECT_EQ(tracks.begin()->first, 0);
  EXPECT_EQ(tracks.rbegin()->first, kN - 1);
  for (const auto& [seq, j] : tracks) {
    ASSERT_EQ(j["site"], "shop");
    ASSERT_EQ(j["utime"].get<int64_t>(), 1'000'000'000 + seq * 66'667) << j.dump();
    ASSERT_EQ(j["people"].get<int>(), 2);
    ASSERT_EQ(j["tracks"].size(), 2u);
    EXPECT_EQ(j["tracks"][0]["id"].get<int64_t>(), 1);
    EXPECT_NEAR(j["tracks"][0]["x"].get<double>(), 0.5 + 0.01 * seq, 1e-9);
    EXPECT_NEAR(j["tracks"][0]["vx"].get<double>(), 0.15, 1e-9);
    EXPECT_EQ(j["tracks"][0]["state"].get<std::string>(), "confirmed");
    EXPECT_EQ(j["tracks"][1]["state"].get<std::string>(), seq >= 50 ? "occluded" : "confirmed") << seq;
  }
  for (const auto& [seq, j] : zones) {
    const int in_east = (0.5 + 0.01 * seq > 1.005) + 1;  // track 2 always inside
    ASSERT_EQ(j["zones"]["east"].get<int>(), in_east) << j.dump();
  }
  // The reporter said goodbye: its last retained status is offline.
  mqtt_test::Subscriber late(broker.port(), "mqtt_out/shop/status", "mqtt-out-late-" + std::to_string(getpid()));
  bool offline = false;
  for (int i = 0; i < 200 && !offline; ++i) {
    for (const auto& m : late.messages()) offline = offline || nlohmann::json::parse(m.payload)["online"] == false;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(offline);
  std::printf("mqtt out across a %.2f s broker restart: %d TRACKS, %zu tracks + %zu zones messages kept, %lld repeats "
              "removed, %d messages received in all\n%s",
              std::chrono::duration<double>(came_up - went_down).count(), kN, tracks.size(), zones.size(), static_cast<long long>(dedup.duplicates()), raw,
              log.c_str());
}

}  // namespace
}  // namespace laflector
