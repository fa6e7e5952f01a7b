// laflector-sim: writes a built-in scenario's, or real trajectories', scans
// (LCM log, ROS 1 bag), ground truth and true site file into a folder.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "common/error.h"
#include "sim/simulate.h"

int main(int argc, char** argv) {
  CLI::App app{"LaFlector scenario simulator"};
  std::string scenario, trajectories, window, out;
  int run = 1, sensors = 4;
  uint64_t seed = 0;
  double duration = 0.0, lead_in = 0.0;
  std::vector<std::string> bumps;
  bool no_odometry = false, exact_odometry = false;
  auto* sc = app.add_option("--scenario", scenario, laflector::sim::scenarioHelp());
  auto* tr = app.add_option("--trajectories", trajectories,
                            "replay real pedestrian trajectories: ETH/UCY obsmat (frame id x z y vx vz vy) or CSV t,person_id,x,y");
  sc->excludes(tr);
  app.add_option("--window", window, "with --trajectories: START,DUR seconds of the file (default: the densest 60 s)")->needs(tr);
  app.add_option("--sensors", sensors, "with --trajectories: LiDARs 1..8 (corners, then wall middles)")->needs(tr)->check(CLI::Range(1, 8));
  app.add_option("--run", run, "run 1..5 (crossing: 180, 180, 120, 90, 60 deg)")->check(CLI::Range(1, 5))->needs(sc);
  app.add_option("--seed", seed, "extra seed (default 0); output is deterministic given scenario (or file, window), run, seed");
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--duration", duration, "simulated seconds (default: the scenario's own)")->needs(sc);
  app.add_option("--lead-in", lead_in, "seconds of empty scene before the scenario starts (default 0)");
  app.add_option("--bump", bumps, "SENSOR,T_S,DX_M,DY_M,DYAW_DEG: knock a sensor at scenario time T (repeatable)");
  app.add_flag("--no-odometry", no_odometry, "robot scenarios: the platform reports no odometry (no /odom, /tf, ODOMETRY)")->needs(sc);
  app.add_flag("--exact-odometry", exact_odometry, "robot scenarios: the odometry reports the true motion")->needs(sc);
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<laflector::sim::SensorBump> b;
    for (const auto& s : bumps) b.push_back(laflector::sim::parseSensorBump(s));
    if (scenario.empty() && trajectories.empty()) throw laflector::ConfigError("give --scenario NAME or --trajectories FILE");
    std::cout << (trajectories.empty()
                      ? laflector::sim::runSimulator(scenario, run, seed, out, duration, lead_in, b, !no_odometry, exact_odometry)
                      : laflector::sim::runTrajectories(trajectories, window, sensors, seed, out, lead_in, b))
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << "laflector-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
