#include "site_runner/site_app.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "site/site.h"
#include "site_runner/site_plan.h"
#include "site_runner/supervisor.h"

namespace laflector::site_runner {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }

void addPlanFlags(CLI::App& cmd, SiteRunOptions& o) {
  cmd.add_option("site", o.site_path, "site file")->required();
  cmd.add_option("--lcm-url", o.lcm_url, "the site's LCM URL")->capture_default_str();
  cmd.add_option("--recording", o.recording, "replay this recording: a node for each site sensor whose topic it holds");
  cmd.add_option("--speed", o.speed, "replay speed of --recording (1 = real time)")->capture_default_str();
  cmd.add_option("--bin-dir", o.bin_dir, "folder of the laflector-* apps (default: this program's)");
  cmd.add_flag("!--no-tracker", o.tracker, "do not start laflector-tracker");
  cmd.add_flag("!--no-report", o.report, "do not start laflector-report");
  cmd.add_flag("!--no-web", o.web, "do not start laflector-web");
  cmd.add_option("--web-listen", o.web_listen, "dashboard address (non-loopback needs --web-token)")->capture_default_str();
  cmd.add_option("--web-token", o.web_token, "dashboard access token");
  cmd.add_option("--tracker-arg", o.tracker_args, "extra laflector-tracker argument (repeat)")->allow_extra_args(false);
  cmd.add_option("--report-arg", o.report_args, "extra laflector-report argument (repeat), e.g. --report-arg=--mqtt "
                                                 "--report-arg=mqtt://127.0.0.1:1883/laflector")
      ->allow_extra_args(false);
}

}  // namespace

int runSiteApp(int argc, char** argv) {
  CLI::App app{"Runs a whole LaFlector site from its site file and keeps it up"};
  app.require_subcommand(1);
  SiteRunOptions o;
  SupervisorOptions so;
  double duration_s = 0;
  auto* up = app.add_subcommand("up", "start a node per sensor, the tracker, the analytics and the dashboard; "
                                      "restart what dies; stop all on SIGINT/SIGTERM");
  addPlanFlags(*up, o);
  up->add_option("--log-dir", so.log_dir, "append each process's output to DIR/<name>.log (default: this terminal)");
  up->add_option("--status-file", so.status_file, "keep a JSON status of every process here");
  up->add_option("--status-interval", so.status_interval_s, "a status line every S seconds (0: on changes only)")
      ->capture_default_str();
  up->add_option("--restart-delay", so.restart_initial_s, "first restart delay [s] (doubles, up to --restart-max)")
      ->capture_default_str();
  up->add_option("--restart-max", so.restart_max_s, "longest restart delay [s]")->capture_default_str();
  up->add_option("--duration", duration_s, "stop everything after S seconds (0: until SIGINT/SIGTERM)");
  auto* plan = app.add_subcommand("plan", "print the commands `up` would run");
  SiteRunOptions po;
  addPlanFlags(*plan, po);
  auto* exec_node = app.add_subcommand("exec-node", "become laflector-node for one sensor of the site (systemd)");
  std::string sensor;
  exec_node->add_option("site", o.site_path, "site file")->required();
  exec_node->add_option("sensor", sensor, "sensor name")->required();
  exec_node->add_option("--lcm-url", o.lcm_url, "the site's LCM URL")->capture_default_str();
  exec_node->add_option("--bin-dir", o.bin_dir, "folder of the laflector-* apps (default: this program's)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (plan->parsed()) {
      for (const auto& c : planSite(site::loadSite(po.site_path), po))
        std::cout << c.name << ": " << shellLine(c.argv) << "\n";
      return 0;
    }
    if (exec_node->parsed()) {
      std::vector<std::string> cmd = nodeCommand(site::loadSite(o.site_path), sensor, o);
      std::vector<char*> args;
      for (auto& a : cmd) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      throw Error("cannot run " + cmd[0] + ": " + std::strerror(errno));
    }
    const auto children = planSite(site::loadSite(o.site_path), o);
    Supervisor sup(children, so, std::cerr);
    g_stop.store(false);
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    std::signal(SIGHUP, onStopSignal);
    return sup.run(g_stop, duration_s);
  } catch (const std::exception& e) {
    std::cerr << "laflector-site: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace laflector::site_runner
