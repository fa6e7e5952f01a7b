#include "node/node.h"

#include <csignal>
#include <chrono>
#include <iostream>
#include <regex>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/sensor_status_t.hpp>

#include "common/error.h"
#include "common/time.h"
#include "sensors/lcm_scan_codec.h"

namespace laflector::node {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop = true; }

using SteadyClock = std::chrono::steady_clock;
double secondsSince(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}
}  // namespace

void installStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
const std::atomic<bool>& globalStopFlag() { return g_stop; }

struct Node::Impl {
  NodeOptions options;
  SourceFactory factory;
  std::unique_ptr<lcm::LCM> lcm;
  std::vector<ScanHook> hooks;
  std::function<BackgroundCheck()> background_check;
  NodeStats stats;
  // status bookkeeping
  int8_t state = laflector_lcm::sensor_status_t::STATE_STARTING;
  SteadyClock::time_point last_status_time, last_scan_time;
  bool have_scan = false;
  int64_t scans_at_last_status = 0;

  void publishStatus(int8_t forced_state = -1) {
    laflector_lcm::sensor_status_t st{};
    const double period = secondsSince(last_status_time);
    st.utime = wallUtime();
    st.sensor = options.sensor;
    st.scan_rate_hz = period > 1e-6 ? static_cast<double>(stats.scans_published - scans_at_last_status) / period : 0.0;
    st.scans_total = stats.scans_published;
    st.scans_dropped = stats.scans_dropped;
    st.beams_no_return = stats.beams_no_return;
    st.beams_invalid = stats.beams_invalid;
    st.reconnects = stats.reconnects;
    st.seconds_since_last_scan = have_scan ? secondsSince(last_scan_time) : -1.0;
    st.background_mismatch = -1.0;
    st.last_error = stats.last_error;
    int8_t s = state;
    if (s == laflector_lcm::sensor_status_t::STATE_OK && st.seconds_since_last_scan > 2.0)
      s = laflector_lcm::sensor_status_t::STATE_STALE;
    if (background_check) {
      const BackgroundCheck c = background_check();
      st.background_mismatch = c.mismatch;
      if (c.bumped && s == laflector_lcm::sensor_status_t::STATE_OK) {
        s = laflector_lcm::sensor_status_t::STATE_BUMPED;
        if (!c.message.empty()) st.last_error = c.message;
      }
    }
    st.state = forced_state >= 0 ? forced_state : s;
    lcm->publish(options.status_channel, &st);
    ++stats.status_published;
    scans_at_last_status = stats.scans_published;
    last_status_time = SteadyClock::now();
  }
};

Node::Node(NodeOptions options, SourceFactory factory) : impl_(std::make_unique<Impl>()) {
  static const std::regex kName("[a-z0-9_]+");
  if (!std::regex_match(options.sensor, kName))
    throw ConfigError("laflector-node: sensor name '" + options.sensor + "' must match [a-z0-9_]+");
  if (options.speed < 0) throw ConfigError("laflector-node: --speed must be >= 0");
  if (options.channel.empty()) options.channel = "SCAN_" + options.sensor;
  if (options.status_channel.empty()) options.status_channel = "STATUS_" + options.sensor;
  if (options.status_period_s <= 0) options.status_period_s = 1.0;
  impl_->options = options;
  impl_->factory = std::move(factory);
  impl_->lcm = std::make_unique<lcm::LCM>(options.lcm_url);
  if (!impl_->lcm->good())
    throw InputError("cannot open LCM URL '" + (options.lcm_url.empty() ? std::string("(default)") : options.lcm_url) + "'");
}

Node::~Node() = default;

void Node::addScanHook(ScanHook hook) { impl_->hooks.push_back(std::move(hook)); }
void Node::setBackgroundCheck(std::function<BackgroundCheck()> check) { impl_->background_check = std::move(check); }
lcm::LCM& Node::lcm() { return *impl_->lcm; }

NodeStats Node::run() {
  Impl& m = *impl_;
  const NodeOptions& o = m.options;
  using laflector_lcm::sensor_status_t;
  const auto start = SteadyClock::now();
  m.last_status_time = start;
  auto stopping = [&] { return stop_.load() || g_stop.load(); };
  auto log = [&](const std::string& line) {
    if (!o.quiet) std::cerr << "laflector-node[" << o.sensor << "]: " << line << "\n";
  };

  std::unique_ptr<sensors::ScanSource> source;
  bool lost = false;  // a live device went away after delivering; counted when it delivers again
  double backoff_s = o.reconnect_min_s;
  int64_t source_skips_seen = 0;
  // Pacing anchor: the first scan's stamp is published at pace_wall0.
  bool paced = false;
  int64_t pace_stamp0 = 0;
  SteadyClock::time_point pace_wall0;
  int64_t last_stamp = 0;
  bool have_last_stamp = false;

  // Sleeps until `until` in small slices, publishing status on time; false if stopping.
  auto sleepUntil = [&](SteadyClock::time_point until) {
    for (;;) {
      if (stopping()) return false;
      if (secondsSince(m.last_status_time) >= o.status_period_s) m.publishStatus();
      const auto now = SteadyClock::now();
      if (now >= until) return true;
      const auto slice = std::min<SteadyClock::duration>(until - now, std::chrono::milliseconds(50));
      std::this_thread::sleep_for(slice);
    }
  };
  auto limitReached = [&] {
    if (o.max_scans > 0 && m.stats.scans_published >= o.max_scans) {
      m.stats.ended_because = "max scans";
      return true;
    }
    if (o.duration_s > 0 && secondsSince(start) >= o.duration_s) {
      m.stats.ended_because = "duration";
      return true;
    }
    return false;
  };

  m.publishStatus();
  while (!limitReached()) {
    if (stopping()) {
      m.stats.ended_because = "stop requested";
      break;
    }
    if (!source) {
      try {
        source = m.factory();
        source_skips_seen = 0;
        backoff_s = o.reconnect_min_s;
        m.state = m.have_scan ? sensor_status_t::STATE_OK : sensor_status_t::STATE_STARTING;
      } catch (const std::exception& e) {
        if (!o.live) throw;
        m.stats.last_error = e.what();
        m.state = sensor_status_t::STATE_ERROR;
        log("cannot open the device (retry in " + std::to_string(static_cast<int>(backoff_s * 1000)) + " ms): " + e.what());
        if (!sleepUntil(SteadyClock::now() + std::chrono::microseconds(static_cast<int64_t>(backoff_s * 1e6))))
          continue;
        backoff_s = std::min(o.reconnect_max_s, backoff_s * 2.0);
        continue;
      }
    }
    sensors::Scan scan;
    bool ok = false;
    try {
      ok = source->next(scan);
    } catch (const std::exception& e) {
      if (!o.live) throw;
      m.stats.last_error = e.what();
      m.state = sensor_status_t::STATE_ERROR;
    }
    const int64_t skips_now = source->skips().total();
    if (skips_now > source_skips_seen) {
      m.stats.scans_dropped += skips_now - source_skips_seen;
      const auto& counts = source->skips().counts();
      if (!counts.empty()) m.stats.last_error = "skipped: " + source->skips().summary();
      source_skips_seen = skips_now;
    }
    if (!ok) {
      if (!o.live) {
        m.stats.ended_because = stopping() ? "stop requested" : "end of input";
        break;
      }
      if (m.state != sensor_status_t::STATE_ERROR)
        m.stats.last_error = "device lost: no scan from " + source->describe();
      log(m.stats.last_error + "; reconnecting");
      m.state = sensor_status_t::STATE_ERROR;
      if (m.have_scan) lost = true;
      source.reset();
      if (!sleepUntil(SteadyClock::now() + std::chrono::microseconds(static_cast<int64_t>(backoff_s * 1e6))))
        continue;
      backoff_s = std::min(o.reconnect_max_s, backoff_s * 2.0);
      continue;
    }
    const std::string problem = sensors::checkScan(scan);
    if (!problem.empty()) {
      ++m.stats.scans_dropped;
      m.stats.last_error = "invalid scan: " + problem;
      continue;
    }
    if (have_last_stamp && scan.stamp_ns <= last_stamp) {
      ++m.stats.scans_dropped;
      m.stats.last_error = "scan stamp not after the previous one (duplicated or out of order)";
      continue;
    }
    // Pacing by the recording's own stamps.
    if (!o.live && o.speed > 0) {
      if (!paced) {
        paced = true;
        pace_stamp0 = scan.stamp_ns;
        pace_wall0 = SteadyClock::now();
      } else {
        const double offset_s = nsToSeconds(scan.stamp_ns - pace_stamp0) / o.speed;
        if (!sleepUntil(pace_wall0 + std::chrono::microseconds(static_cast<int64_t>(offset_s * 1e6)))) continue;
      }
    }
    last_stamp = scan.stamp_ns;
    have_last_stamp = true;
    if (lost) {
      lost = false;
      ++m.stats.reconnects;
      log("device back (reconnect " + std::to_string(m.stats.reconnects) + ")");
    }
    scan.sensor = o.sensor;
    scan.seq = m.stats.scans_published;
    if (o.restamp) scan.stamp_ns = utimeToNs(wallUtime());
    const laflector_lcm::scan_t msg = sensors::toLcm(scan);
    m.lcm->publish(o.channel, &msg);
    ++m.stats.scans_published;
    const sensors::BeamCounts bc = sensors::countBeams(scan);
    m.stats.beams_no_return += bc.no_return;
    m.stats.beams_invalid += bc.invalid;
    m.have_scan = true;
    m.last_scan_time = SteadyClock::now();
    m.state = sensor_status_t::STATE_OK;
    for (auto& hook : m.hooks) hook(scan, *m.lcm);
    if (secondsSince(m.last_status_time) >= o.status_period_s) m.publishStatus();
  }
  if (m.stats.ended_because.empty()) m.stats.ended_because = "stop requested";
  m.publishStatus(sensor_status_t::STATE_ENDED);
  return m.stats;
}

}  // namespace laflector::node
