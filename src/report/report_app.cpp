#include "report/report_app.h"

#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <lcm/lcm-cpp.hpp>

#include "analytics/tracks.h"
#include "common/error.h"
#include "common/time.h"
#include "influx/influx_sink.h"
#include "report/live.h"
#include "report/mqtt_out.h"
#include "report/report.h"

namespace laflector::report {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

int runLive(const ReportAppOptions& o, const site::Site& site, const ReportOptions& ro) {
  lcm::LCM lcm(o.lcm_url);
  if (!lcm.good()) throw InputError("cannot open LCM URL '" + o.lcm_url + "'");
  LiveZoneCounts live(lcm, site, ro.analytics);
  std::unique_ptr<influx::InfluxSink> sink;
  if (!o.influx_url.empty()) sink = std::make_unique<influx::InfluxSink>(influx::parseInfluxUrl(o.influx_url));
  std::unique_ptr<MqttReport> mqtt;
  if (!o.mqtt_url.empty()) mqtt = std::make_unique<MqttReport>(lcm, site, mqtt::parseMqttUrl(o.mqtt_url));
  if (sink || mqtt) {
    live.setOnUpdate([&](int64_t utime, const std::vector<analytics::LivePerson>& people,
                         const std::vector<std::pair<double, double>>& v, const analytics::LiveCounts& c) {
      if (sink) {
        influx::writeTracks(*sink, site.name, utime * 1000, people, v);
        influx::writeCounts(*sink, site, utime * 1000, c);
      }
      if (mqtt) mqtt->update(utime, people, v, c);
    });
  }
  g_stop = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const int64_t start_us = wallUtime();
  while (!g_stop) {
    if (o.live_duration_s > 0 && (wallUtime() - start_us) * 1e-6 >= o.live_duration_s) break;
    if (o.live_max_messages > 0 && live.messages() >= o.live_max_messages) break;
    if (lcm.handleTimeout(100) < 0) throw InputError("LCM receive failed on '" + o.lcm_url + "'");
    if (mqtt) mqtt->tick(wallUtime());
  }
  std::fprintf(stderr, "laflector-report: live: %lld TRACKS messages, %lld ZONE_COUNTS published, skipped: %s\n",
               static_cast<long long>(live.messages()), static_cast<long long>(live.published()),
               live.skips().summary().c_str());
  if (sink) {
    if (!sink->flush(std::chrono::milliseconds(static_cast<int64_t>(o.influx_flush_s * 1000))))
      std::fprintf(stderr, "laflector-report: InfluxDB not reachable at the end: %s\n", sink->stats().last_error.c_str());
    std::fprintf(stderr, "laflector-report: InfluxDB %s\n", sink->summary().c_str());
  }
  if (mqtt) {
    if (!mqtt->sink().flush(std::chrono::milliseconds(static_cast<int64_t>(o.mqtt_flush_s * 1000))))
      std::fprintf(stderr, "laflector-report: MQTT broker not reachable at the end: %s\n",
                   mqtt->sink().stats().last_error.c_str());
    std::fprintf(stderr, "laflector-report: MQTT %s\n", mqtt->sink().summary().c_str());
  }
  if (!o.out_dir.empty()) {
    ReportOptions r = ro;
    r.tracks_label = "live " + o.lcm_url;
    const auto out = writeReport(site, live.tracks(), o.out_dir, r);
    std::printf("unique visitors %d, max concurrent %d, report in %s/index.html\n", out.result.unique_visitors,
                out.result.max_concurrent, o.out_dir.c_str());
  }
  return 0;
}

}  // namespace

int runReportApp(const ReportAppOptions& o) {
  const site::Site site = site::loadSite(o.site_path);
  ReportOptions ro;
  if (!o.options_path.empty()) ro.analytics = analytics::loadAnalyticsOptions(o.options_path);
  ro.title = o.title;
  if (o.lcm_url.empty() && (!o.mqtt_url.empty() || !o.influx_url.empty()))
    throw ConfigError("--mqtt and --influx are live outputs: they need --lcm-url");
  if (!o.lcm_url.empty()) {
    if (!o.tracks_path.empty()) throw ConfigError("give --tracks or --lcm-url, not both");
    return runLive(o, site, ro);
  }
  if (o.tracks_path.empty()) throw ConfigError("--tracks TRACKS.csv is required (or --lcm-url for live counts)");
  if (o.out_dir.empty()) throw ConfigError("--out DIR is required with --tracks");
  SkipCounter skips(o.tracks_path);
  const analytics::TrackSet tracks = analytics::loadTracksCsv(o.tracks_path, &skips);
  ro.tracks_label = std::filesystem::path(o.tracks_path).filename().string();  // a file name, never a machine's folder
  const auto out = writeReport(site, tracks, o.out_dir, ro);
  if (skips.total() > 0) std::fprintf(stderr, "laflector-report: skipped rows: %s\n", skips.summary().c_str());
  std::printf("unique visitors %d, max concurrent %d, report in %s/index.html\n", out.result.unique_visitors,
              out.result.max_concurrent, o.out_dir.c_str());
  return 0;
}

}  // namespace laflector::report
