// mqtt::MqttSink against nothing (bounded queue, counted drops) and against a
// real mosquitto that is restarted mid-stream (nothing lost, repeats only as
// QoS 1 allows, removed by SequenceDedup).
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "common/error.h"
#include "mosquitto_server.h"
#include "mqtt/mqtt_sink.h"

namespace laflector::mqtt {
namespace {

using namespace std::chrono_literals;

TEST(MqttUrlTest, ParsesHostPortPrefix) {
  const auto o = parseMqttUrl("mqtt://10.0.0.5:1884/shop/a");
  EXPECT_EQ(o.host, "10.0.0.5");
  EXPECT_EQ(o.port, 1884);
  EXPECT_EQ(o.prefix, "shop/a");
  const auto d = parseMqttUrl("mqtt://broker");
  EXPECT_EQ(d.host, "broker");
  EXPECT_EQ(d.port, 1883);
  EXPECT_EQ(d.prefix, "laflector");
  EXPECT_THROW(parseMqttUrl("http://x:1883"), ConfigError);
  EXPECT_THROW(parseMqttUrl("mqtt://x:port"), ConfigError);
  EXPECT_THROW(parseMqttUrl("mqtt://x:1883x"), ConfigError);
  EXPECT_THROW(parseMqttUrl("mqtt://:1883"), ConfigError);
  EXPECT_THROW(parseMqttUrl("mqtt://x:70000"), ConfigError);
  EXPECT_THROW(parseMqttUrl("mqtt://x/a/#"), ConfigError);
}

TEST(SequenceDedupTest, KeepsEachTopicRunSeqOnce) {
  SequenceDedup d;
  EXPECT_TRUE(d.accept("t", 1, 0));
  EXPECT_TRUE(d.accept("t", 1, 1));
  EXPECT_FALSE(d.accept("t", 1, 1));
  EXPECT_TRUE(d.accept("t", 2, 1));  // another run of the publisher
  EXPECT_TRUE(d.accept("u", 1, 1));  // another topic
  EXPECT_TRUE(d.accept("t", 1, 3));  // a gap is not a repeat
  EXPECT_TRUE(d.accept("t", 1, 2));  // ... and may be filled later
  EXPECT_FALSE(d.accept("t", 1, 0));
  EXPECT_EQ(d.duplicates(), 2);
  // Memory is bounded: far older than the newest counts as a repeat.
  for (int64_t s = 4; s < 10000; ++s) ASSERT_TRUE(d.accept("t", 1, s));
  EXPECT_FALSE(d.accept("t", 1, 5));
  EXPECT_EQ(d.duplicates(), 3);
}

TEST(MqttSinkTest, BoundedQueueCountsDropsWhileTheBrokerIsAway) {
  MqttOptions o;
  o.port = mqtt_test::freeTcpPort();  // nothing listens there
  o.queue_capacity = 100;
  o.retry_initial_ms = 20;
  o.retry_max_ms = 50;
  MqttSink sink(o);
  for (int i = 0; i < 150; ++i) sink.publish("t/x", std::to_string(i));
  EXPECT_FALSE(sink.flush(300ms));
  const auto s = sink.stats();
  EXPECT_EQ(s.enqueued, 150);
  EXPECT_EQ(s.dropped_overflow, 50);
  EXPECT_EQ(s.pending, 100);
  EXPECT_EQ(s.delivered, 0);
  EXPECT_EQ(s.connects, 0);
  EXPECT_FALSE(s.connected);
  EXPECT_NE(s.last_error.find("connect"), std::string::npos) << s.last_error;
  EXPECT_NE(sink.summary().find("dropped 50 (queue full)"), std::string::npos) << sink.summary();
}

TEST(MqttSinkTest, RealBrokerRestartLosesNothing) {
  if (mqtt_test::mosquittoBinary().empty()) GTEST_SKIP() << "mosquitto not installed (apt-get install mosquitto)";
  mqtt_test::MosquittoServer broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  mqtt_test::Subscriber sub(broker.port(), "sinktest/#", "sinktest-sub-" + std::to_string(getpid()));
  for (int i = 0; i < 200 && sub.connects() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(sub.connects(), 1);
  std::this_thread::sleep_for(100ms);  // SUBACK
  MqttOptions o;
  o.port = broker.port();
  o.retry_initial_ms = 50;
  o.retry_max_ms = 200;
  MqttSink sink(o);
  constexpr int kN = 300;
  for (int i = 0; i < kN; ++i) {
    if (i == 100) {
      ASSERT_TRUE(sink.flush(5s)) << sink.summary();
      broker.stop();  // 100 more while it is away, then 100 once it is back
    }
    if (i == 200) {
      ASSERT_TRUE(broker.start()) << broker.log();
    }
    sink.publish("sinktest/seq", std::to_string(i));
    std::this_thread::sleep_for(3ms);
  }
  ASSERT_TRUE(sink.flush(10s)) << sink.summary();
  std::set<int> got;
  for (int k = 0; k < 500; ++k) {
    got.clear();
    for (const auto& m : sub.messages()) got.insert(std::stoi(m.payload));
    if (static_cast<int>(got.size()) == kN) break;
    std::this_thread::sleep_for(20ms);
  }
  const auto s = sink.stats();
  EXPECT_EQ(static_cast<int>(got.size()), kN) << sink.summary();
  EXPECT_EQ(*got.begin(), 0);
  EXPECT_EQ(*got.rbegin(), kN - 1);
  EXPECT_EQ(s.delivered, kN);
  EXPECT_EQ(s.dropped_overflow, 0);
  EXPECT_EQ(s.connects, 2) << sink.summary();
  EXPECT_GE(sub.connects(), 2);
  // Repeats are possible only for what was in flight when the broker went away.
  int repeats = 0;
  std::map<int, int> n;
  for (const auto& m : sub.messages()) repeats += n[std::stoi(m.payload)]++ > 0;
  EXPECT_LE(repeats, o.max_inflight);
  std::printf("mqtt sink across a broker restart: %d published, %d distinct received, %d repeats, %s\n", kN,
              static_cast<int>(got.size()), repeats, sink.summary().c_str());
}

}  // namespace
}  // namespace laflector::mqtt
