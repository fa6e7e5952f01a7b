// laflector-web: the live dashboard of a site in a browser (TRACKS and
// STATUS_* from LCM; the page at /, the state at /api/state and over /ws).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "web/web_app.h"

int main(int argc, char** argv) {
  CLI::App app{"LaFlector live dashboard: site plan, people and trails, zone and line counts, sensor health"};
  laflector::web::WebAppOptions o;
  app.add_option("--site", o.site_path, "site file (sensors, map, zones, counting lines)")->required();
  app.add_option("--lcm-url", o.lcm_url, "LCM URL to read TRACKS and STATUS_* from (default: LCM's)");
  app.add_option("--listen", o.listen, "HOST:PORT to serve on (default 127.0.0.1:8080; non-local needs --token)");
  app.add_option("--token", o.token, "required in every request (?token= or Authorization: Bearer)");
  app.add_option("--assets", o.asset_dir, "folder of the page's files (default: the shipped web/, see common/data_path.h)");
  app.add_option("--options", o.options_path, "analytics options YAML (AnalyticsOptions keys)");
  app.add_option("--chart-step", o.chart_step_s, "occupancy chart: one point per this many seconds (default 10)");
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0 = until Ctrl-C)");
  CLI11_PARSE(app, argc, argv);
  try {
    return laflector::web::runWebApp(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "laflector-web: %s\n", e.what());
    return 1;
  }
}
