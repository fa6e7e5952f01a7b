#pragma once
/// @file The whole job of laflector-train, so tests can run it in-process.
///
/// `--detector trees`: gathers labelled clusters (training_data.h) from the
/// training part of the held-apart split of the labelled real recordings, the
/// static real recordings (negatives on their learnt background) and simulated
/// scenes, trains the random forest and saves it. `--detector cnn`: the
/// occupancy-image network's data export and training (trainCnn, train_cnn.cpp).

#include <iosfwd>
#include <string>
#include <vector>

#include "detection/trees_detector.h"
#include "training/training_data.h"

namespace CLI {
class App;
}

namespace laflector::training {

struct TrainArgs {
  std::string detector = "trees";   ///< trees | cnn
  std::string data_dir = "../shared/data";  ///< the real recordings (data README layout)
  std::string out;                  ///< model file to write (default: the shipped model path)
  std::string listing;              ///< optional: write the data listing and figures here
  bool real = true;                 ///< use the labelled and static real recordings
  std::vector<std::string> sim_scenarios = {"crossing", "multi", "crowd", "standing"};  ///< run 1 of each
  DataOptions data;
  detection::TreesTrainOptions trees;
  std::string cnn_data_dir = "/tmp/laflector_cnn_data";  ///< cnn: where the exported images go
  int cnn_steps = 2500;             ///< cnn: training steps of scripts/train_cnn.py
};

void addTrainFlags(CLI::App& app, TrainArgs& args);
/// Returns the exit code (0); throws laflector::Error on bad input.
int runTrainApp(const TrainArgs& args, std::ostream& out);

/// The trees part: samples from every source, then trainTreesModel.
int trainTrees(const TrainArgs& args, std::ostream& out);
/// The cnn part (train_cnn.cpp).
int trainCnn(const TrainArgs& args, std::ostream& out);

}  // namespace laflector::training
