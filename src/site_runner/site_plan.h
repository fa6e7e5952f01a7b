#pragma once
/// @file Which processes run a site: `laflector-site up SITE.yaml` starts a
/// laflector-node per sensor that has a driver (driver_ini/driver_section in
/// the site file) or a recording (--recording FILE holding its topic), the
/// tracker (laflector-tracker --live), the analytics (laflector-report
/// --lcm-url) and, when laflector-web is installed beside it, the dashboard.

#include <string>
#include <vector>

#include "site/site.h"

namespace laflector::site_runner {

struct SiteRunOptions {
  std::string site_path;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";  ///< the site's LCM network (ttl=0: this host only)
  std::string bin_dir;       ///< where the laflector-* apps are; empty = beside this executable
  std::string recording;     ///< a recording: a node replays it for each site sensor whose topic it holds
  double speed = 1.0;        ///< replay speed of --recording (1 = real time)
  bool tracker = true;
  bool report = true;
  bool web = true;           ///< the dashboard, when laflector-web is in bin_dir
  std::string web_listen = "127.0.0.1:8080";  ///< loopback unless told otherwise
  std::string web_token;     ///< required for a non-loopback web_listen
  std::vector<std::string> tracker_args;  ///< extra laflector-tracker flags
  std::vector<std::string> report_args;   ///< extra laflector-report flags (--mqtt URL, --influx URL)
};

/// One supervised process.
struct ChildSpec {
  std::string name;               ///< node_<sensor>, tracker, report, web
  std::vector<std::string> argv;  ///< argv[0] is the executable's path
  /// A child that exits 0 by itself (a node whose recording ended) is done;
  /// one that fails or is killed is restarted.
  bool restart_on_success = false;
};

/// The processes of a site, nodes first. Throws ConfigError naming the site
/// file for: no sensor with a driver or recording, a driver without a
/// section, a missing app, a non-local web address without a token.
std::vector<ChildSpec> planSite(const site::Site& site, const SiteRunOptions& options);

/// laflector-node's argv for one sensor with a driver (the systemd unit
/// laflector-node@<sensor> runs this through `laflector-site exec-node`).
std::vector<std::string> nodeCommand(const site::Site& site, const std::string& sensor, const SiteRunOptions& options);

/// A sensor's driver .ini: a relative path is looked up beside the site file,
/// then in the shipped data (dataPath, e.g. "drivers/sim.ini"); as given otherwise.
std::string resolveDriverIni(const site::Site& site, const std::string& driver_ini);

/// The folder of laflector-* apps: options.bin_dir, else this executable's.
std::string appDir(const SiteRunOptions& options);

/// "a b 'c d'": argv as a shell would need it (for logs).
std::string shellLine(const std::vector<std::string>& argv);

}  // namespace laflector::site_runner
