#include "importer/import_job.h"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/progress.h"
#include "common/skip_counter.h"
#include "common/time.h"
#include "sensors/lcm_scan_codec.h"
#include "sensors/scan_source.h"
#include "sensors/site_resolver.h"
#include "site/site.h"

namespace laflector::importer {
namespace {

constexpr const char* kSkipNotInSite = "topic not in site file";

/// Writes events to the LCM log in utime order within a window.
class OrderedLogWriter {
 public:
  OrderedLogWriter(const std::string& path, int64_t window_us) : log_(path, "w"), path_(path), window_us_(window_us) {
    if (!log_.good()) throw Error(path + ": cannot create the LCM log");
  }

  void add(int64_t utime, const std::string& channel, std::vector<uint8_t> data) {
    pending_.emplace(std::make_pair(utime, counter_++), Event{channel, std::move(data)});
    newest_ = std::max(newest_, utime);
    while (!pending_.empty() && pending_.begin()->first.first < newest_ - window_us_) writeFront();
  }

  void finish() {
    while (!pending_.empty()) writeFront();
  }

  int64_t written() const { return written_; }
  int64_t outOfOrder() const { return out_of_order_; }

 private:
  struct Event {
    std::string channel;
    std::vector<uint8_t> data;
  };

  void writeFront() {
    auto it = pending_.begin();
    const int64_t utime = it->first.first;
    if (written_ > 0 && utime < last_written_) ++out_of_order_;
    last_written_ = std::max(last_written_, utime);
    lcm::LogEvent ev{};
    ev.eventnum = written_;
    ev.timestamp = utime;
    ev.channel = it->second.channel;
    ev.datalen = static_cast<int32_t>(it->second.data.size());
    ev.data = it->second.data.data();
    if (log_.writeEvent(&ev) != 0) throw Error(path_ + ": write failed");
    ++written_;
    pending_.erase(it);
  }

  lcm::LogFile log_;
  std::string path_;
  int64_t window_us_;
  std::map<std::pair<int64_t, uint64_t>, Event> pending_;
  uint64_t counter_ = 0;
  int64_t newest_ = INT64_MIN;
  int64_t last_written_ = INT64_MIN;
  int64_t written_ = 0;
  int64_t out_of_order_ = 0;
};

std::string clockName(sensors::Clock c) { return c == sensors::Clock::kHeaderStamp ? "header" : "record"; }

}  // namespace

sensors::Clock parseClock(const std::string& name) {
  if (name == "header") return sensors::Clock::kHeaderStamp;
  if (name == "record") return sensors::Clock::kRecordTime;
  throw ConfigError("--clock must be 'header' or 'record', not '" + name + "'");
}

ImportSummary runImport(const ImportOptions& options) {
  std::optional<site::Site> site;
  if (!options.site_path.empty()) site = site::loadSite(options.site_path);

  sensors::SourceOptions so;
  so.clock = options.clock;
  so.topics = options.topics;
  so.quiet = options.quiet;
  std::unique_ptr<sensors::ScanSource> src = sensors::openRecording(options.input, so);
  // With a site: the rule every app shares (sensors/site_resolver.h).
  std::optional<sensors::SiteResolver> resolver;
  if (site) {
    resolver.emplace(*site, *src, options.topics);
    if (!resolver->note().empty() && !options.quiet) std::cerr << "laflector-import: " << resolver->note() << "\n";
  }

  ImportSummary sum;
  sum.input = options.input;
  sum.format = sensors::formatName(sensors::detectFormat(options.input));
  sum.describe = src->describe();
  sum.out = options.out;
  sum.clock = options.clock;

  SkipCounter skips(options.input);
  skips.setQuiet(options.quiet);
  OrderedLogWriter writer(options.out, static_cast<int64_t>(options.reorder_window_s * 1e6));
  std::map<std::string, std::size_t> index;  // topic -> sensors[i]
  Progress progress("import " + options.input, 1000, options.progress);

  sensors::Scan scan;
  int64_t n = 0;
  while (src->next(scan)) {
    if ((++n & 63) == 0) progress.update(static_cast<int64_t>(src->progress() * 1000));
    auto it = index.find(scan.topic);
    if (it == index.end()) {
      SensorSummary s;
      s.topic = scan.topic;
      s.sensor = scan.sensor;
      s.channel = "SCAN_" + scan.sensor;
      if (site) {
        const int k = resolver->sensorFor(scan);
        const site::SensorConfig* cfg = k >= 0 ? &site->sensors[static_cast<std::size_t>(k)] : nullptr;
        if (!cfg) {
          ++sum.unmapped_topics[scan.topic];
          skips.skip(kSkipNotInSite, "topic " + scan.topic + " is not in site file " + options.site_path +
                                         "; its scans are skipped");
          continue;
        }
        s.sensor = cfg->name;
        s.channel = cfg->channel;
      }
      it = index.emplace(scan.topic, sum.sensors.size()).first;
      sum.sensors.push_back(s);
    }
    SensorSummary& s = sum.sensors[it->second];
    scan.sensor = s.sensor;
    if (s.scans == 0) {
      s.first_ns = scan.stamp_ns;
      s.beams_min = s.beams_max = scan.size();
      s.fov_deg = scan.fovRad() * 180.0 / 3.14159265358979323846;
    }
    ++s.scans;
    s.last_ns = scan.stamp_ns;
    s.beams_min = std::min(s.beams_min, scan.size());
    s.beams_max = std::max(s.beams_max, scan.size());
    s.beams += static_cast<int64_t>(scan.size());
    const sensors::BeamCounts c = sensors::countBeams(scan);
    s.no_return += c.no_return;
    s.invalid += c.invalid;
    const laflector_lcm::scan_t msg = sensors::toLcm(scan);
    std::vector<uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    writer.add(msg.utime, s.channel, std::move(buf));
  }
  writer.finish();
  progress.finish();

  for (const auto& [topic, count] : src->skipsByTopic()) {
    auto it = index.find(topic);
    if (it != index.end()) sum.sensors[it->second].skipped += count;
  }
  for (const auto& [reason, count] : src->skips().counts()) sum.skips[reason] += count;
  for (const auto& [reason, count] : skips.counts()) sum.skips[reason] += count;
  for (const auto& [reason, count] : sum.skips) sum.skips_total += count;
  sum.scans_written = writer.written();
  sum.out_of_order_written = writer.outOfOrder();
  return sum;
}

std::string formatSummary(const ImportSummary& s) {
  std::ostringstream o;
  char line[512];
  o << "laflector-import: " << s.describe << " -> " << s.out << " (clock: " << clockName(s.clock) << ")\n";
  std::snprintf(line, sizeof line, "%-20s %-26s %-22s %7s %8s %9s %8s %9s %16s %9s %7s\n", "sensor", "channel",
                "topic", "scans", "rate_Hz", "beams", "fov_deg", "span_s", "no_return", "invalid", "skips");
  o << line;
  for (const auto& x : s.sensors) {
    const std::string beams = x.beams_min == x.beams_max ? std::to_string(x.beams_min)
                                                         : std::to_string(x.beams_min) + "-" + std::to_string(x.beams_max);
    const double pct = x.beams > 0 ? 100.0 * static_cast<double>(x.no_return) / static_cast<double>(x.beams) : 0.0;
    char nr[64];
    std::snprintf(nr, sizeof nr, "%lld (%.1f%%)", static_cast<long long>(x.no_return), pct);
    std::snprintf(line, sizeof line, "%-20s %-26s %-22s %7lld %8.2f %9s %8.1f %9.2f %16s %9lld %7lld\n",
                  x.sensor.c_str(), x.channel.c_str(), x.topic.c_str(), static_cast<long long>(x.scans), x.rateHz(),
                  beams.c_str(), x.fov_deg, x.spanS(), nr, static_cast<long long>(x.invalid),
                  static_cast<long long>(x.skipped));
    o << line;
  }
  for (const auto& [topic, n] : s.unmapped_topics) {
    o << "not in the site file (skipped): " << topic << " (" << n << " scans)\n";
  }
  o << "total: " << s.scans_written << " scans written";
  if (s.out_of_order_written > 0) o << " (" << s.out_of_order_written << " out of utime order beyond the window)";
  o << "; skips: ";
  if (s.skips.empty()) {
    o << "none";
  } else {
    bool first = true;
    for (const auto& [reason, n] : s.skips) {
      o << (first ? "" : ", ") << reason << " " << n;
      first = false;
    }
  }
  o << "\n";
  return o.str();
}

}  // namespace laflector::importer
