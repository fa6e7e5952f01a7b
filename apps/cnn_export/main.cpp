// laflector-cnn-export: the occupancy-image network's training data (until
// laflector-train --detector cnn takes it over).
#include <CLI/CLI.hpp>
#include <iostream>

#include "cnn_data/training_export.h"

int main(int argc, char** argv) {
  laflector::cnn_data::ExportOptions o;
  bool no_sim = false;
  CLI::App app{"Write the CNN detector's training images (labelled recordings with their split, simulated scenes)"};
  app.add_option("--data", o.data_dir, "folder of the shared recordings (../shared/data)")->required();
  app.add_option("--out", o.out_dir, "output folder (inputs.bits, targets.bits, index.csv, size.txt, listing.txt)")->required();
  app.add_option("--sim-runs", o.sim_runs, "runs per simulated scenario");
  app.add_flag("--no-sim", no_sim, "no simulated scenes");
  app.add_flag("--quiet", o.quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);
  if (no_sim) o.sim_scenarios.clear();
  try {
    std::cout << laflector::cnn_data::exportTrainingData(o).text;
  } catch (const std::exception& e) {
    std::cerr << "laflector-cnn-export: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
