// laflector-train --detector cnn: exports the occupancy-image network's
// training data (cnn_data::exportTrainingData) and runs its training script
// (scripts/train_cnn.py, PyTorch from scripts/packages-train.txt).
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "cnn_data/training_export.h"
#include "common/data_path.h"
#include "common/error.h"
#include "detection/person_detector.h"
#include "training/train_app.h"

namespace laflector::training {

namespace {
std::string shellQuoted(const std::string& s) { return "'" + s + "'"; }
}  // namespace

int trainCnn(const TrainArgs& a, std::ostream& out) {
  const std::string python = "/usr/bin/python3";  // Debian's python3-torch installs for the system interpreter
  if (std::system((python + " -c 'import torch' >/dev/null 2>&1").c_str()) != 0) {
    throw ConfigError("laflector-train --detector cnn needs PyTorch for " + python +
                      ": install it with `bash scripts/setup.sh scripts/packages-train.txt` (python3-torch)");
  }
  cnn_data::ExportOptions o;
  o.data_dir = a.data_dir;
  o.out_dir = a.cnn_data_dir;
  const cnn_data::ExportSummary sum = cnn_data::exportTrainingData(o);
  out << sum.text;
  if (a.out.empty()) requireBuildTree("laflector-train without --out (it rewrites the shipped model)");
  const std::string model = a.out.empty() ? detection::defaultModelPath("cnn") : a.out;
  std::string cmd = python + " " + shellQuoted(dataPath("scripts/train_cnn.py")) + " --data " + shellQuoted(o.out_dir) +
                    " --out " + shellQuoted(model) + " --steps " + std::to_string(a.cnn_steps);
  // The shipped model's reference pair (tests/data/cnn) goes with it.
  if (a.out.empty()) cmd += " --reference " + shellQuoted(sourceTreePath("tests/data/cnn"));
  out << "running: " << cmd << "\n" << std::flush;
  if (std::system(cmd.c_str()) != 0) throw InputError("laflector-train: training script failed: " + cmd);
  out << "wrote " << model << " and " << std::filesystem::path(model).replace_extension(".txt").string() << "\n";
  return 0;
}

}  // namespace laflector::training
