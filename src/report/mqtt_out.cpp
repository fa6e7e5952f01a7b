#include "report/mqtt_out.h"

#include <cmath>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "common/time.h"
#include "laflector_lcm/sensor_status_t.hpp"

namespace laflector::report {

std::string sensorStateName(int state) {
  using S = laflector_lcm::sensor_status_t;
  switch (state) {
    case S::STATE_STARTING: return "starting";
    case S::STATE_OK: return "ok";
    case S::STATE_STALE: return "stale";
    case S::STATE_ERROR: return "error";
    case S::STATE_ENDED: return "ended";
    case S::STATE_BUMPED: return "bumped";
    case S::STATE_LOST: return "lost";
    case S::STATE_POOR: return "poor";
    default: return "unknown";
  }
}

namespace {
/// JSON has no NaN/inf: such a number is written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

MqttReport::MqttReport(lcm::LCM& lcm, const site::Site& site, mqtt::MqttOptions options)
    : lcm_(lcm), site_(site), run_(wallUtime()) {
  base_ = options.prefix + "/" + site_.name;
  for (const auto& s : site_.sensors) {
    sensor_state_[s.name] = "unknown";
    subs_.push_back(lcm_.subscribe(s.statusChannel(), &MqttReport::onStatus, this));
  }
  options.will_topic = topic("status");
  options.will_payload = nlohmann::json{{"site", site_.name}, {"run", run_}, {"online", false}}.dump();
  sink_ = std::make_unique<mqtt::MqttSink>(std::move(options));
}

MqttReport::~MqttReport() {
  for (auto* s : subs_) lcm_.unsubscribe(s);
  publishStatus(wallUtime(), false);  // a clean stop says so (the will is for a crash)
  sink_.reset();                      // delivers what is queued for up to 2 s
}

std::string MqttReport::topic(const std::string& name) const { return base_ + "/" + name; }

void MqttReport::onStatus(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::sensor_status_t* msg) {
  if (sensor_state_.count(msg->sensor)) sensor_state_[msg->sensor] = sensorStateName(msg->state);
}

void MqttReport::update(int64_t utime, const std::vector<analytics::LivePerson>& people,
                        const std::vector<std::pair<double, double>>& v, const analytics::LiveCounts& c) {
  ++messages_;
  nlohmann::json tracks = nlohmann::json::array();
  for (std::size_t i = 0; i < people.size(); ++i) {
    tracks.push_back({{"id", people[i].id},
                      {"x", num(people[i].x_m)},
                      {"y", num(people[i].y_m)},
                      {"vx", num(i < v.size() ? v[i].first : 0.0)},
                      {"vy", num(i < v.size() ? v[i].second : 0.0)},
                      {"state", people[i].occluded ? "occluded" : "confirmed"}});
  }
  nlohmann::json t{{"seq", seq_["tracks"]++}, {"run", run_},     {"site", site_.name},
                   {"utime", utime},          {"people", c.people_total}, {"tracks", std::move(tracks)}};
  sink_->publish(topic("tracks"), t.dump());
  nlohmann::json zones = nlohmann::json::object(), lines = nlohmann::json::object();
  for (std::size_t z = 0; z < site_.zones.size() && z < c.zone_counts.size(); ++z) zones[site_.zones[z].name] = c.zone_counts[z];
  for (std::size_t l = 0; l < site_.lines.size() && l < c.line_entries.size(); ++l)
    lines[site_.lines[l].name] = {{"entries", c.line_entries[l]}, {"exits", c.line_exits[l]}};
  nlohmann::json zj{{"seq", seq_["zones"]++}, {"run", run_},   {"site", site_.name},      {"utime", utime},
                    {"people", c.people_total}, {"zones", zones}, {"lines", lines}};
  sink_->publish(topic("zones"), zj.dump());
}

void MqttReport::tick(int64_t wall_utime) {
  if (wall_utime - last_status_us_ < 1000000) return;
  publishStatus(wall_utime, true);
}

void MqttReport::publishStatus(int64_t wall_utime, bool online) {
  last_status_us_ = wall_utime;
  const auto s = sink_->stats();
  nlohmann::json j{{"seq", seq_["status"]++},
                   {"run", run_},
                   {"site", site_.name},
                   {"utime", wall_utime},
                   {"online", online},
                   {"tracks_messages", messages_},
                   {"sensors", sensor_state_},
                   {"mqtt", {{"delivered", s.delivered}, {"dropped", s.dropped_overflow}, {"pending", s.pending}}}};
  sink_->publish(topic("status"), j.dump(), true);
}

}  // namespace laflector::report
