#pragma once
/// @file MQTT out for long-running sites, over libmosquitto (Debian
/// libmosquitto-dev): messages are queued and published by a background
/// thread at QoS 1 (the broker acknowledges each one).
///
/// Surviving a broker restart: messages wait in a bounded queue while the
/// broker is away and the client reconnects with backoff; a message leaves
/// the queue only when the broker has acknowledged it (PUBACK). Messages are
/// dropped only when the queue overflows (the oldest first), and counted
/// (Stats::dropped_overflow). QoS 1 is at-least-once: a message whose
/// acknowledgement was lost in a disconnection is sent again, so every
/// payload carries a sequence number (per topic, with the publisher's run id)
/// and a subscriber keeps each (topic, run, seq) once (SequenceDedup).

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>

namespace laflector::mqtt {

struct MqttOptions {
  std::string host = "127.0.0.1";
  int port = 1883;
  std::string prefix = "laflector";   ///< topics are <prefix>/<site>/<name>
  std::string client_id;              ///< empty: "laflector-<pid>"
  int qos = 1;                        ///< 0, 1 or 2
  std::size_t queue_capacity = 20000; ///< messages held while the broker is away
  int max_inflight = 20;              ///< published but not yet acknowledged, at most
  int keepalive_s = 5;                ///< broker ping period (also how fast a dead link is noticed)
  int retry_initial_ms = 100;         ///< first reconnect backoff
  int retry_max_ms = 2000;            ///< backoff cap (doubles each failure)
  std::string will_topic;             ///< last will (e.g. <prefix>/<site>/status), empty = none
  std::string will_payload;           ///< published retained by the broker when this client vanishes
};

/// Parses "mqtt://host[:port][/prefix]" (port default 1883, prefix default
/// "laflector"); throws ConfigError naming the URL.
MqttOptions parseMqttUrl(const std::string& url, MqttOptions base = {});

class MqttSink {
 public:
  struct Stats {
    int64_t enqueued = 0;          ///< messages accepted by publish()
    int64_t delivered = 0;         ///< messages the broker acknowledged
    int64_t dropped_overflow = 0;  ///< oldest messages dropped because the queue was full
    int64_t pending = 0;           ///< queued or in flight
    int64_t connects = 0;          ///< successful connections (1 + reconnects)
    int64_t disconnects = 0;       ///< connections lost
    int64_t resent = 0;            ///< messages published again after a lost connection
    bool connected = false;
    std::string last_error;
  };

  explicit MqttSink(MqttOptions options);
  /// Tries to deliver what is queued for up to 2 s, then disconnects.
  ~MqttSink();
  MqttSink(const MqttSink&) = delete;
  MqttSink& operator=(const MqttSink&) = delete;

  /// Queues `payload` for `topic` (never blocks on the network). Retained
  /// messages are kept by the broker for subscribers that come later.
  void publish(const std::string& topic, std::string payload, bool retain = false);
  /// Blocks until everything queued is acknowledged or `timeout` passes;
  /// true when nothing is pending.
  bool flush(std::chrono::milliseconds timeout);
  Stats stats() const;
  /// "delivered N, pending N, dropped N (queue full), reconnects N, resent N".
  std::string summary() const;
  const MqttOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What a subscriber keeps of an at-least-once stream: each (topic, run, seq)
/// once. Not thread-safe.
class SequenceDedup {
 public:
  /// True the first time (topic, run, seq) is seen, false for a repeat.
  bool accept(const std::string& topic, int64_t run, int64_t seq);
  int64_t duplicates() const { return duplicates_; }

 private:
  std::map<std::pair<std::string, int64_t>, std::set<int64_t>> seen_;
  int64_t duplicates_ = 0;
};

}  // namespace laflector::mqtt
