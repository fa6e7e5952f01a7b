#pragma once
/// @file laflector-report --mqtt: the live analytics as JSON on MQTT
/// (mqtt::MqttSink, QoS 1, bounded queue). Topics under <prefix>/<site>/:
///   tracks  every TRACKS update:  {"seq","run","site","utime","people",
///           "tracks":[{"id","x","y","vx","vy"}]}  (confirmed and occluded, site frame [m], [m/s])
///   zones   every TRACKS update:  {"seq","run","site","utime","people",
///           "zones":{name: people now}, "lines":{name: {"entries","exits"}}}
///   status  once a second, retained: {"seq","run","site","utime","online":true,
///           "tracks_messages","sensors":{name: state},"mqtt":{"delivered","dropped","pending"}}
///           (the broker publishes {"online":false} retained when the reporter vanishes)
/// "seq" counts the messages of each topic from 0 and "run" (the reporter's
/// start time [us]) tells restarts apart: a subscriber keeps each (topic, run,
/// seq) once (mqtt::SequenceDedup), since QoS 1 may deliver a message twice.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analytics/live_counter.h"
#include "mqtt/mqtt_sink.h"
#include "site/site.h"

namespace lcm {
class LCM;
class ReceiveBuffer;
class Subscription;
}  // namespace lcm
namespace laflector_lcm {
class sensor_status_t;
}

namespace laflector::report {

class MqttReport {
 public:
  /// Subscribes STATUS_<sensor> of the site's sensors on `lcm` (for the
  /// status topic); `lcm` must outlive this object.
  MqttReport(lcm::LCM& lcm, const site::Site& site, mqtt::MqttOptions options);
  ~MqttReport();
  MqttReport(const MqttReport&) = delete;
  MqttReport& operator=(const MqttReport&) = delete;

  /// One TRACKS update (LiveZoneCounts::UpdateFn): publishes tracks and zones.
  void update(int64_t utime, const std::vector<analytics::LivePerson>& people,
              const std::vector<std::pair<double, double>>& velocities, const analytics::LiveCounts& counts);
  /// Publishes status when a second has passed since the last (call often).
  void tick(int64_t wall_utime);
  mqtt::MqttSink& sink() { return *sink_; }
  std::string topic(const std::string& name) const;

 private:
  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const laflector_lcm::sensor_status_t* msg);
  void publishStatus(int64_t wall_utime, bool online);

  lcm::LCM& lcm_;
  const site::Site site_;
  std::string base_;  // <prefix>/<site>
  int64_t run_ = 0;
  std::map<std::string, int64_t> seq_;
  std::map<std::string, std::string> sensor_state_;
  std::vector<lcm::Subscription*> subs_;
  int64_t messages_ = 0, last_status_us_ = 0;
  std::unique_ptr<mqtt::MqttSink> sink_;
};

/// "starting", "ok", "stale", "error", "ended", "bumped" ("unknown" otherwise).
std::string sensorStateName(int state);

}  // namespace laflector::report
