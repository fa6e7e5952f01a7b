// laflector-node: one sensor (driver, simulated device or recording) -> SCAN_<name> on LCM.
#include <CLI/CLI.hpp>
#include <iostream>

#include "node/node_app.h"

int main(int argc, char** argv) {
  laflector::node::NodeAppOptions o;
  CLI::App app{"One sensor -> its LCM channel SCAN_<name>, with STATUS_<name> once a second"};
  app.add_option("--sensor", o.node.sensor, "sensor name [a-z0-9_]+")->required();
  app.add_option("--lcm-url", o.node.lcm_url, "LCM URL (default: LCM_DEFAULT_URL, else udpm ttl=0)");
  app.add_option("--input", o.input, "recording to publish");
  app.add_option("--topic", o.topic, "topic/channel of the recording");
  app.add_option("--driver-ini", o.driver_ini, "MRPT hwdrivers .ini file (live device)");
  app.add_option("--driver-section", o.driver_section, "section of the .ini file");
  app.add_flag("--sim", o.sim_device, "start the simulated Hokuyo and read it through the MRPT driver");
  app.add_option("--sim-frames", o.sim_frames, "publish N frames of the simulated room (no device)");
  app.add_option("--sim-rate", o.sim_rate_hz, "simulated scan rate [Hz]");
  app.add_option("--speed", o.node.speed, "recordings: 1 real time, k faster, 0 as fast as possible");
  app.add_option("--duration", o.node.duration_s, "stop after S seconds");
  app.add_option("--max-scans", o.node.max_scans, "stop after N scans");
  app.add_option("--device-timeout", o.device_timeout_s, "reopen a live device silent this long [s]");
  app.add_flag("--restamp", o.node.restamp, "stamp scans with the wall clock at publish time");
  app.add_flag("--detections", o.detections, "also publish DETECTIONS_<name> (detections on the node)");
  app.add_option("--background", o.background, "learnt background_<name>.yaml (default: learn online)");
  app.add_option("--detector-options", o.detector_options, "detector options YAML");
  app.add_option("--bump-reference", o.bump_reference, "reference background_<name>.yaml: report bumps on STATUS");
  app.add_option("--bump-options", o.bump_options, "bump check options YAML (maps/bump_default.yaml)");
  app.add_option("--mount", o.mount, "scan plane height: leg or torso")->check(CLI::IsMember({"leg", "torso"}));
  app.add_flag("--quiet", o.node.quiet, "no log lines");
  CLI11_PARSE(app, argc, argv);
  try {
    laflector::node::runNodeApp(o);
  } catch (const std::exception& e) {
    std::cerr << "laflector-node: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
