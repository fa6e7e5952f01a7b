#pragma once
/// @file The whole job of laflector-report, callable from tests.
///   offline: --site SITE --tracks TRACKS.csv --out DIR [--options A.yaml]
///   live:    --site SITE --lcm-url URL [--duration S] [--max-messages N] [--out DIR]
///            (TRACKS in, ZONE_COUNTS out; with --out a report of the run is
///            written when it ends; --influx http://host:port/db also writes
///            tracks and counts to InfluxDB, see influx/influx_sink.h;
///            --mqtt mqtt://host:port/prefix publishes them as JSON, see
///            report/mqtt_out.h)

#include <cstdint>
#include <string>

namespace laflector::report {

struct ReportAppOptions {
  std::string site_path;
  std::string tracks_path;
  std::string out_dir;
  std::string options_path;  ///< AnalyticsOptions YAML ("" = defaults)
  std::string title;
  std::string lcm_url;       ///< non-empty = live mode
  double live_duration_s = 0.0;   ///< 0 = until SIGINT/SIGTERM
  int64_t live_max_messages = 0;  ///< 0 = no limit
  std::string influx_url;         ///< live: also write tracks and counts to http://host:port/db
  double influx_flush_s = 10.0;   ///< live: at the end, wait this long for the database
  std::string mqtt_url;           ///< live: also publish JSON to mqtt://host:port/prefix (report/mqtt_out.h)
  double mqtt_flush_s = 10.0;     ///< live: at the end, wait this long for the broker
};

/// Runs the job; returns the process exit code. Throws laflector::Error on
/// bad input (the app prints it on one line).
int runReportApp(const ReportAppOptions& options);

}  // namespace laflector::report
