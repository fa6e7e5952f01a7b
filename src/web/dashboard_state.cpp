#include "web/dashboard_state.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "laflector_lcm/sensor_status_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "mapping/static_map.h"
#include "report/live.h"

namespace laflector::web {
namespace {

using nlohmann::json;

std::string trackStateName(int8_t s) {
  switch (s) {
    case laflector_lcm::track_t::STATE_TENTATIVE: return "tentative";
    case laflector_lcm::track_t::STATE_CONFIRMED: return "confirmed";
    case laflector_lcm::track_t::STATE_COASTING: return "coasting";
    case laflector_lcm::track_t::STATE_DELETED: return "deleted";
    case laflector_lcm::track_t::STATE_OCCLUDED: return "occluded";
    default: return "state " + std::to_string(s);
  }
}

std::string sensorStateName(int8_t s) {
  switch (s) {
    case laflector_lcm::sensor_status_t::STATE_STARTING: return "STARTING";
    case laflector_lcm::sensor_status_t::STATE_OK: return "OK";
    case laflector_lcm::sensor_status_t::STATE_STALE: return "STALE";
    case laflector_lcm::sensor_status_t::STATE_ERROR: return "ERROR";
    case laflector_lcm::sensor_status_t::STATE_ENDED: return "ENDED";
    case laflector_lcm::sensor_status_t::STATE_BUMPED: return "BUMPED";
    case laflector_lcm::sensor_status_t::STATE_LOST: return "LOST";
    case laflector_lcm::sensor_status_t::STATE_POOR: return "POOR";
    default: return "STATE " + std::to_string(s);
  }
}

json point(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

/// Occupied runs of the site's map, or an empty list without one.
json walls(const site::Site& site) {
  json out = {{"cell_m", 0.0}, {"runs", json::array()}};
  if (site.map.empty()) return out;
  namespace fs = std::filesystem;
  fs::path path(site.map);
  if (path.is_relative() && !site.source_path.empty()) path = fs::path(site.source_path).parent_path() / path;
  const mapping::StaticMap map = mapping::StaticMap::load(path.string());
  const double cell = map.resolution();
  out["cell_m"] = cell;
  for (int cy = 0; cy < map.sizeY(); ++cy) {
    for (int cx = 0; cx < map.sizeX();) {
      if (map.cell(cx, cy) != mapping::CellState::kOccupied) {
        ++cx;
        continue;
      }
      const int begin = cx;
      while (cx < map.sizeX() && map.cell(cx, cy) == mapping::CellState::kOccupied) ++cx;
      out["runs"].push_back({map.xMin() + begin * cell, map.xMin() + cx * cell, map.yMin() + (cy + 0.5) * cell});
    }
  }
  return out;
}

}  // namespace

json sitePlan(const site::Site& site) {
  json plan;
  plan["name"] = site.name;
  plan["walls"] = walls(site);
  plan["zones"] = json::array();
  for (const auto& z : site.zones) {
    json poly = json::array();
    for (const auto& p : z.polygon) poly.push_back(point(p));
    plan["zones"].push_back({{"name", z.name}, {"polygon", poly}});
  }
  plan["lines"] = json::array();
  for (const auto& l : site.lines) plan["lines"].push_back({{"name", l.name}, {"a", point(l.a)}, {"b", point(l.b)}});
  plan["sensors"] = json::array();
  for (const auto& s : site.sensors) {
    json j = {{"name", s.name}, {"x", nullptr}, {"y", nullptr}, {"yaw", nullptr}};
    if (s.pose) {
      j["x"] = s.pose->x;
      j["y"] = s.pose->y;
      j["yaw"] = s.pose->yaw;
    }
    plan["sensors"].push_back(j);
  }
  return plan;
}

DashboardState::DashboardState(const site::Site& site, const DashboardOptions& options)
    : site_(site), options_(options) {
  if (!(options_.history_step_s > 0) || !(options_.history_s >= options_.history_step_s) ||
      !(options_.status_timeout_s > 0) || !(options_.restart_after_backstep_s >= 0))
    throw ConfigError("dashboard options: history_step_s > 0, history_s >= history_step_s, status_timeout_s > 0 "
                      "and restart_after_backstep_s >= 0 are required");
  for (const auto& s : site_.sensors) sensors_[s.name];
  reset();
}

void DashboardState::reset() {
  counter_.emplace(site_, options_.analytics);
  dwell_.emplace(site_, options_.analytics);
  any_ = false;
  tracks_ = json::array();
  history_.clear();
  history_changed_ = true;
}

bool DashboardState::onTracks(const laflector_lcm::tracks_t& msg, int64_t recv_wall_utime) {
  std::vector<report::TrackedPerson> people;
  std::vector<int64_t> non_finite;
  if (!report::trackedPeople(msg, people, &non_finite)) {
    skips_.skip("bad tracks_t", "ntracks " + std::to_string(msg.ntracks) + " does not match the array");
    return false;
  }
  if (any_) {
    const int64_t back_us = last_utime_ - msg.utime;
    if (back_us > static_cast<int64_t>(options_.restart_after_backstep_s * 1e6)) {
      ++restarts_;
      reset();
    } else if (msg.utime == last_utime_ && msg.update_seq == last_seq_) {
      skips_.skip("repeated TRACKS", "update_seq " + std::to_string(msg.update_seq));
      return false;
    } else if (back_us > 0) {
      skips_.skip("out-of-order TRACKS", "utime " + std::to_string(msg.utime) + " after " + std::to_string(last_utime_));
      return false;
    }
  }
  for (const int64_t id : non_finite) skips_.skip("non-finite track position", "track " + std::to_string(id));
  std::vector<analytics::LivePerson> live;
  live.reserve(people.size());
  tracks_ = json::array();
  for (const auto& p : people) {
    live.push_back({p.id, p.x_m, p.y_m});
    tracks_.push_back({{"id", p.id}, {"x", p.x_m}, {"y", p.y_m}, {"vx", p.vx_mps}, {"vy", p.vy_mps},
                       {"state", trackStateName(p.state)}});
  }
  const double t_s = static_cast<double>(msg.utime) * 1e-6;
  counter_->update(t_s, live);
  dwell_->update(t_s, live);
  any_ = true;
  last_utime_ = msg.utime;
  last_seq_ = msg.update_seq;
  last_recv_utime_ = recv_wall_utime;
  ++accepted_;

  const auto index = static_cast<int64_t>(std::floor(t_s / options_.history_step_s));
  const int n = static_cast<int>(people.size());
  if (history_.empty() || history_.back().index < index) {
    history_.push_back({index, n});
    history_changed_ = true;
  } else if (history_.back().index == index && n > history_.back().people) {
    history_.back().people = n;
    history_changed_ = true;
  }
  const auto keep = static_cast<int64_t>(std::ceil(options_.history_s / options_.history_step_s));
  while (!history_.empty() && history_.front().index <= index - keep) history_.pop_front();
  return true;
}

void DashboardState::onStatus(const laflector_lcm::sensor_status_t& msg, int64_t recv_wall_utime) {
  if (!site::isValidSensorName(msg.sensor)) return;  // nothing a page should show
  // Sensors outside the site are shown too, up to a bound (LCM is open to anyone on the network).
  if (!sensors_.count(msg.sensor) && sensors_.size() >= site_.sensors.size() + 64) return;
  SensorSeen& s = sensors_[msg.sensor];
  s.any = true;
  s.state = msg.state;
  s.recv_wall_utime = recv_wall_utime;
  s.rate_hz = std::isfinite(msg.scan_rate_hz) ? msg.scan_rate_hz : 0.0;
  s.scans_dropped = msg.scans_dropped;
  s.last_error = msg.last_error;
}

json DashboardState::state(int64_t wall_utime) const {
  json j;
  j["utime"] = any_ ? last_utime_ : 0;
  j["seq"] = any_ ? last_seq_ : 0;
  j["recv_utime"] = any_ ? last_recv_utime_ : 0;
  j["tracks"] = tracks_;
  const analytics::LiveCounts& c = counter_->counts();
  j["people"] = any_ ? c.people_total : 0;
  j["zones"] = json::object();
  j["dwell"] = json::object();
  const auto& d = dwell_->dwell();
  for (std::size_t z = 0; z < site_.zones.size(); ++z) {
    j["zones"][site_.zones[z].name] = any_ ? c.zone_counts[z] : 0;
    j["dwell"][site_.zones[z].name] = {
        {"now_mean_s", d[z].dwell_now_mean_s}, {"visits", d[z].visits_ended}, {"mean_s", d[z].dwell_mean_s}};
  }
  j["lines"] = json::object();
  for (std::size_t i = 0; i < site_.lines.size(); ++i)
    j["lines"][site_.lines[i].name] = {{"entries", c.line_entries[i]}, {"exits", c.line_exits[i]}};
  j["sensors"] = json::object();
  j["sensor_info"] = json::object();
  for (const auto& [name, s] : sensors_) {
    const double age_s = s.any ? static_cast<double>(wall_utime - s.recv_wall_utime) * 1e-6 : -1.0;
    std::string st = "NO STATUS";
    if (s.any) st = age_s > options_.status_timeout_s ? "SILENT" : sensorStateName(s.state);
    j["sensors"][name] = st;
    j["sensor_info"][name] = {
        {"rate_hz", s.rate_hz}, {"scans_dropped", s.scans_dropped}, {"last_error", s.last_error}, {"age_s", age_s}};
  }
  j["skipped"] = skips_.total();
  return j;
}

json DashboardState::history() const {
  json t = json::array(), people = json::array();
  for (const auto& b : history_) {
    t.push_back(static_cast<double>(b.index) * options_.history_step_s);
    people.push_back(b.people);
  }
  return {{"step_s", options_.history_step_s}, {"t", t}, {"people", people}};
}

bool DashboardState::takeHistoryChanged() {
  const bool c = history_changed_;
  history_changed_ = false;
  return c;
}

}  // namespace laflector::web
