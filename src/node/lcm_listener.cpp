#include "node/lcm_listener.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <regex>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/scan_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>

#include "common/error.h"
#include "common/time.h"
#include "sensors/lcm_scan_codec.h"

namespace laflector::node {

double SensorSummary::rateHz() const {
  if (scans < 2 || last_utime <= first_utime) return 0.0;
  return static_cast<double>(scans - 1) / (static_cast<double>(last_utime - first_utime) * 1e-6);
}

namespace {

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

void accumulate(ListenResult& r, const std::string& channel, const void* data, int size) {
  ++r.messages;
  ++r.per_channel[channel];
  if (startsWith(channel, "SCAN_")) {
    laflector_lcm::scan_t m{};
    sensors::Scan scan;
    std::string err;
    if (m.decode(data, 0, size) < 0 || !sensors::fromLcm(m, channel, scan, err)) {
      ++r.malformed;
      return;
    }
    SensorSummary& s = r.scans[channel];
    s.channel = channel;
    s.sensor = scan.sensor;
    const auto n = static_cast<int64_t>(scan.size());
    if (s.scans == 0) {
      s.beams_min = s.beams_max = n;
      s.first_utime = m.utime;
      s.first_seq = m.seq;
    } else if (m.seq != s.last_seq + 1) {
      ++s.seq_gaps;
    }
    s.beams_min = std::min(s.beams_min, n);
    s.beams_max = std::max(s.beams_max, n);
    s.beams_total += n;
    const sensors::BeamCounts bc = sensors::countBeams(scan);
    s.no_return += bc.no_return;
    s.invalid += bc.invalid;
    s.fov_deg = scan.fovRad() * 180.0 / M_PI;
    s.last_utime = m.utime;
    s.last_seq = m.seq;
    ++s.scans;
  } else if (startsWith(channel, "STATUS_")) {
    laflector_lcm::sensor_status_t m{};
    if (m.decode(data, 0, size) < 0) {
      ++r.malformed;
      return;
    }
    StatusSummary& s = r.statuses[channel];
    s.channel = channel;
    ++s.messages;
    s.state = m.state;
    s.scans_total = m.scans_total;
    s.scans_dropped = m.scans_dropped;
    s.reconnects = m.reconnects;
    s.max_reconnects = std::max(s.max_reconnects, m.reconnects);
    s.beams_no_return = m.beams_no_return;
    s.beams_invalid = m.beams_invalid;
    s.last_error = m.last_error;
  }
}

struct ListenHandler {
  ListenResult* result;
  lcm::LogFile* log = nullptr;
  std::chrono::steady_clock::time_point last;
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    accumulate(*result, channel, rbuf->data, static_cast<int>(rbuf->data_size));
    last = std::chrono::steady_clock::now();
    if (log) {
      lcm::LogEvent ev{};
      ev.eventnum = result->messages - 1;
      ev.timestamp = rbuf->recv_utime;
      ev.channel = channel;
      ev.datalen = static_cast<int32_t>(rbuf->data_size);
      ev.data = rbuf->data;
      log->writeEvent(&ev);
    }
  }
};

const char* stateName(int s) {
  switch (s) {
    case 0: return "starting";
    case 1: return "ok";
    case 2: return "stale";
    case 3: return "error";
    case 4: return "ended";
    case 5: return "bumped";
    case 6: return "lost";
    default: return "?";
  }
}

}  // namespace

ListenResult listen(const ListenOptions& options, const std::atomic<bool>* stop) {
  lcm::LCM lcm(options.lcm_url);
  if (!lcm.good()) throw InputError("cannot open LCM URL '" + options.lcm_url + "'");
  ListenResult result;
  std::unique_ptr<lcm::LogFile> log;
  if (!options.out_log.empty()) {
    log = std::make_unique<lcm::LogFile>(options.out_log, "w");
    if (!log->good()) throw InputError("cannot write LCM log '" + options.out_log + "'");
  }
  ListenHandler handler{&result, log.get(), std::chrono::steady_clock::now()};
  lcm::Subscription* sub = lcm.subscribe(options.channels, &ListenHandler::handle, &handler);
  const auto start = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  for (;;) {
    if (stop && stop->load()) break;
    if (options.max_messages > 0 && result.messages >= options.max_messages) break;
    if (options.max_duration_s > 0 && since(start) >= options.max_duration_s) break;
    if (result.messages == 0 && since(start) >= options.first_message_timeout_s) break;
    if (result.messages > 0 && since(handler.last) >= options.idle_timeout_s) break;
    if (lcm.handleTimeout(50) < 0) break;
  }
  lcm.unsubscribe(sub);
  return result;
}

std::vector<LogEvent> readLogEvents(const std::string& path) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError("cannot read LCM log '" + path + "'");
  std::vector<LogEvent> out;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    LogEvent e;
    e.timestamp_us = ev->timestamp;
    e.channel = ev->channel;
    const auto* p = static_cast<const uint8_t*>(ev->data);
    e.data.assign(p, p + ev->datalen);
    out.push_back(std::move(e));
  }
  return out;
}

ListenResult summarizeLog(const std::string& path, const std::string& channels) {
  const std::regex re(channels);
  ListenResult result;
  for (const LogEvent& e : readLogEvents(path))
    if (std::regex_match(e.channel, re)) accumulate(result, e.channel, e.data.data(), static_cast<int>(e.data.size()));
  return result;
}

std::string formatSummary(const ListenResult& r) {
  std::ostringstream o;
  char buf[512];
  for (const auto& [ch, s] : r.scans) {
    std::snprintf(buf, sizeof buf,
                  "sensor %s (%s): %lld scans, %.2f Hz, %lld..%lld beams, fov %.1f deg, %.2f s, "
                  "no-return %lld, invalid %lld, seq gaps %lld\n",
                  s.sensor.c_str(), ch.c_str(), static_cast<long long>(s.scans), s.rateHz(),
                  static_cast<long long>(s.beams_min), static_cast<long long>(s.beams_max), s.fov_deg,
                  static_cast<double>(s.last_utime - s.first_utime) * 1e-6, static_cast<long long>(s.no_return),
                  static_cast<long long>(s.invalid), static_cast<long long>(s.seq_gaps));
    o << buf;
  }
  for (const auto& [ch, s] : r.statuses) {
    std::snprintf(buf, sizeof buf,
                  "status %s: %lld reports, last state %s, scans %lld, dropped %lld, reconnects %lld%s%s\n",
                  ch.c_str(), static_cast<long long>(s.messages), stateName(s.state),
                  static_cast<long long>(s.scans_total), static_cast<long long>(s.scans_dropped),
                  static_cast<long long>(s.max_reconnects), s.last_error.empty() ? "" : ", last error: ",
                  s.last_error.c_str());
    o << buf;
  }
  if (r.scans.empty() && r.statuses.empty()) o << "no LaFlector messages (" << r.messages << " messages)\n";
  if (r.malformed > 0) o << "malformed packets: " << r.malformed << "\n";
  return o.str();
}

}  // namespace laflector::node
