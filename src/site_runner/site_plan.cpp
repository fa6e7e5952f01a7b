#include "site_runner/site_plan.h"

#include <unistd.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "common/data_path.h"
#include "common/error.h"
#include "common/listen_address.h"
#include "sensors/scan_source.h"

namespace laflector::site_runner {
namespace fs = std::filesystem;

std::string appDir(const SiteRunOptions& o) {
  if (!o.bin_dir.empty()) return o.bin_dir;
  return fs::path(executablePath()).parent_path().string();
}

namespace {

std::string app(const SiteRunOptions& o, const std::string& name, bool required) {
  const std::string p = appDir(o) + "/laflector-" + name;
  if (::access(p.c_str(), X_OK) != 0) {
    if (required) throw ConfigError("laflector-site: " + p + " is missing (build or install laflector-" + name + ")");
    return "";
  }
  return p;
}

/// Topic names without the leading slash (recordings differ).
std::string bare(const std::string& topic) { return !topic.empty() && topic.front() == '/' ? topic.substr(1) : topic; }

}  // namespace

std::string resolveDriverIni(const site::Site& site, const std::string& ini) {
  if (ini.empty() || fs::path(ini).is_absolute()) return ini;
  const fs::path beside = fs::path(site.source_path).parent_path() / ini;
  if (fs::exists(beside)) return beside.lexically_normal().string();
  const std::string shipped = dataPath(ini);
  if (fs::exists(shipped)) return shipped;
  return ini;
}

std::vector<std::string> nodeCommand(const site::Site& site, const std::string& sensor, const SiteRunOptions& o) {
  const site::SensorConfig* s = site.findByName(sensor);
  if (!s) throw ConfigError(site.source_path + ": no sensor '" + sensor + "'");
  if (s->driver_ini.empty())
    throw ConfigError(site.source_path + ": sensor '" + sensor + "' has no driver_ini (a live device to read)");
  if (s->driver_section.empty())
    throw ConfigError(site.source_path + ": sensor '" + sensor + "' has driver_ini but no driver_section");
  return {app(o, "node", true), "--sensor", s->name,          "--driver-ini", resolveDriverIni(site, s->driver_ini),
          "--driver-section",   s->driver_section, "--lcm-url", o.lcm_url};
}

std::vector<ChildSpec> planSite(const site::Site& site, const SiteRunOptions& o) {
  std::vector<ChildSpec> out;
  std::set<std::string> recorded;
  if (!o.recording.empty()) {
    sensors::SourceOptions so;
    so.quiet = true;
    for (const auto& t : sensors::openRecording(o.recording, so)->topics()) recorded.insert(bare(t.topic));
  }
  for (const auto& s : site.sensors) {
    if (!s.driver_ini.empty()) {
      out.push_back({"node_" + s.name, nodeCommand(site, s.name, o)});
    } else if (recorded.count(bare(s.topic))) {
      std::ostringstream speed;
      speed << o.speed;
      out.push_back({"node_" + s.name,
                     {app(o, "node", true), "--sensor", s.name, "--input", o.recording, "--topic", s.topic, "--speed",
                      speed.str(), "--lcm-url", o.lcm_url},
                     false});
    }
  }
  if (out.empty())
    throw ConfigError(site.source_path + ": no sensor has a driver (driver_ini/driver_section)" +
                      (o.recording.empty() ? std::string(" and no --recording was given")
                                           : " or a topic in " + o.recording));
  if (o.tracker) {
    ChildSpec t{"tracker", {app(o, "tracker", true), "--site", site.source_path, "--live", "--lcm-url", o.lcm_url}};
    t.argv.insert(t.argv.end(), o.tracker_args.begin(), o.tracker_args.end());
    out.push_back(std::move(t));
  }
  if (o.report) {
    ChildSpec r{"report", {app(o, "report", true), "--site", site.source_path, "--lcm-url", o.lcm_url}};
    r.argv.insert(r.argv.end(), o.report_args.begin(), o.report_args.end());
    out.push_back(std::move(r));
  }
  if (o.web) {
    const ListenAddress listen = parseListenAddress(o.web_listen, "laflector-site --web-listen");
    requireTokenOffLoopback(listen, o.web_token, "laflector-site --web-listen");
    const std::string web = app(o, "web", false);
    if (!web.empty()) {
      ChildSpec w{"web", {web, "--site", site.source_path, "--lcm-url", o.lcm_url, "--listen", listen.text()}};
      if (!o.web_token.empty()) w.argv.insert(w.argv.end(), {"--token", o.web_token});
      out.push_back(std::move(w));
    }
  }
  return out;
}

std::string shellLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                         "_-./:=@%+,") == std::string::npos;
    if (plain) {
      line += a;
      continue;
    }
    line += '\'';
    for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

}  // namespace laflector::site_runner
