#pragma once
/// @file The whole job of laflector-web, callable from tests:
///   --site SITE.yaml [--lcm-url URL] [--listen HOST:PORT] [--token TOKEN]
///   [--assets DIR] [--options ANALYTICS.yaml] [--chart-step S] [--duration S]
/// Subscribes TRACKS and STATUS_.* on LCM, keeps the dashboard state
/// (dashboard_state.h) and serves it (web_server.h): the page at /, the state
/// at /api/state and over /ws after every TRACKS message, the site plan at
/// /api/site, the occupancy chart at /api/history. When no TRACKS message
/// came for a second the state is sent again (same seq) so the page's sensor
/// states stay current.

#include <string>

namespace laflector::web {

struct WebAppOptions {
  std::string site_path;
  std::string lcm_url;                  ///< "" = LCM's default (LCM_DEFAULT_URL or udpm)
  std::string listen = "127.0.0.1:8080";
  std::string token;
  std::string asset_dir;                ///< "" = webAssetDir()
  std::string options_path;             ///< AnalyticsOptions YAML ("" = defaults)
  std::string tracks_channel = "TRACKS";
  double chart_step_s = 10.0;           ///< occupancy chart: one point per this many seconds
  double duration_s = 0.0;              ///< 0 = until SIGINT/SIGTERM
};

/// Runs until stopped; returns the exit code. Throws laflector::Error on bad
/// options (the app prints it on one line). Prints the address it serves.
int runWebApp(const WebAppOptions& options);

}  // namespace laflector::web
