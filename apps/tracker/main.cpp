// laflector-tracker: fused multi-sensor people tracking, offline on a recording or live on LCM.
#include <CLI/CLI.hpp>
#include <iostream>

#include "tracker_app/tracker_cli.h"

int main(int argc, char** argv) {
  laflector::tracker_app::TrackerAppArgs args;
  CLI::App app{"Tracks people over every sensor of a site: offline (--input) or live (--live)"};
  laflector::tracker_app::addTrackerFlags(app, args);
  CLI11_PARSE(app, argc, argv);
  try {
    laflector::tracker_app::runTrackerApp(args);
  } catch (const std::exception& e) {
    std::cerr << "laflector-tracker: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
