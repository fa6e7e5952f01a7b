// laflector-detect: per-scan person detections of a recording as CSV t,sensor,x,y,score.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "detect_app/detect_app.h"

int main(int argc, char** argv) {
  CLI::App app{"laflector-detect"};
  laflector::detect_app::DetectArgs args;
  laflector::detect_app::addDetectFlags(app, args);
  CLI11_PARSE(app, argc, argv);
  try {
    laflector::detect_app::runDetect(args, std::cout);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "laflector-detect: " << e.what() << "\n";
    return 1;
  }
}
