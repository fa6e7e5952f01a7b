// laflector-cnn-export: the occupancy-image network's training data (until
// laflector-train --detector cnn takes it over).
#include <CLI/CLI.hpp>
#include <iostream>

#include "cnn_data/labelled_data.h"
#include "common/error.h"
#include "cnn_data/training_export.h"

int main(int argc, char** argv) {
  laflector::cnn_data::ExportOptions o;
  bool no_sim = false, figures = false, train_part = false;
  std::string options;
  int stride = 1;
  CLI::App app{"Write the CNN detector's training images (labelled recordings with their split, simulated scenes)"};
  app.add_option("--data", o.data_dir, "folder of the shared recordings (../shared/data)")->required();
  app.add_option("--out", o.out_dir, "output folder (inputs.bits, targets.bits, index.csv, size.txt, listing.txt)");
  app.add_flag("--figures", figures, "instead: P/R and PeTra figures of a detector on the labelled recordings");
  app.add_option("--options", options, "--figures: detector options YAML (detector: cnn, use_background: false, ...)");
  app.add_option("--stride", stride, "--figures: score every n-th labelled scan");
  app.add_flag("--train-part", train_part, "--figures: score the training part (tuning) instead of the test part");
  app.add_option("--sim-runs", o.sim_runs, "runs per simulated scenario");
  app.add_flag("--no-sim", no_sim, "no simulated scenes");
  app.add_flag("--quiet", o.quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);
  if (no_sim) o.sim_scenarios.clear();
  try {
    if (figures) {
      const auto det = options.empty() ? laflector::detection::DetectorOptions{}
                                       : laflector::detection::DetectorOptions::fromYaml(options);
      std::cout << laflector::cnn_data::heldOutReport(o.data_dir, det, stride, train_part);
    } else {
      if (o.out_dir.empty()) throw laflector::ConfigError("--out is required");
      std::cout << laflector::cnn_data::exportTrainingData(o).text;
    }
  } catch (const std::exception& e) {
    std::cerr << "laflector-cnn-export: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
