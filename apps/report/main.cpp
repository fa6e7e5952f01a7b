// laflector-report: analytics of a tracks log (HTML page, summary.json, CSVs,
// PNGs) or, with --lcm-url, live zone counts on ZONE_COUNTS.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "report/report_app.h"

int main(int argc, char** argv) {
  CLI::App app{"LaFlector analytics report: people over time, visitors, zone dwell, line counts, heatmap"};
  laflector::report::ReportAppOptions o;
  app.add_option("--site", o.site_path, "site file (zones, counting lines)")->required();
  app.add_option("--tracks", o.tracks_path, "tracks CSV (t,track_id,x,y,vx,vy) or ground truth (t,person_id,x,y)");
  app.add_option("--out", o.out_dir, "output folder (index.html, summary.json, CSV, PNG)");
  app.add_option("--options", o.options_path, "analytics options YAML (AnalyticsOptions keys)");
  app.add_option("--title", o.title, "page title");
  app.add_option("--lcm-url", o.lcm_url, "live: subscribe TRACKS here, publish ZONE_COUNTS");
  app.add_option("--duration", o.live_duration_s, "live: stop after this many seconds (0 = until Ctrl-C)");
  app.add_option("--max-messages", o.live_max_messages, "live: stop after this many TRACKS messages (0 = no limit)");
  app.add_option("--influx", o.influx_url, "live: also write tracks and counts to InfluxDB (http://host:port/db)");
  app.add_option("--mqtt", o.mqtt_url, "live: also publish tracks, zones and status as JSON (mqtt://host:port/prefix)");
  CLI11_PARSE(app, argc, argv);
  try {
    return laflector::report::runReportApp(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "laflector-report: %s\n", e.what());
    return 1;
  }
}
