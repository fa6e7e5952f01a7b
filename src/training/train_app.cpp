#include "training/train_app.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "common/data_path.h"
#include "common/error.h"

namespace laflector::training {

void addTrainFlags(CLI::App& app, TrainArgs& a) {
  app.description("Trains a learned person detector (trees: OpenCV random forest on cluster features) from the\n"
                  "training part of the labelled real recordings, the static real recordings and simulated scenes.");
  app.add_option("--detector", a.detector, "trees | cnn")->capture_default_str();
  app.add_option("--data", a.data_dir, "folder of the real recordings (ros1/, labels/)")->capture_default_str();
  app.add_option("--out", a.out, "model file to write (default, from the build tree: the shipped model in maps/models/)");
  app.add_option("--listing", a.listing, "write the training data listing and figures to this file");
  app.add_flag("!--no-real", a.real, "simulated scenes only");
  app.add_option("--sim", a.sim_scenarios, "simulated scenarios (run 1 of each; none: --sim '')")->capture_default_str();
  app.add_option("--trees", a.trees.max_trees, "trees: forest size")->capture_default_str();
  app.add_option("--max-depth", a.trees.max_depth, "trees: depth")->capture_default_str();
  app.add_option("--min-samples", a.trees.min_sample_count, "trees: samples a node needs to be split")
      ->capture_default_str();
  app.add_option("--seed", a.trees.seed, "trees: RNG seed")->capture_default_str();
  app.add_option("--cnn-data", a.cnn_data_dir, "cnn: folder for the exported training images")->capture_default_str();
  app.add_option("--cnn-steps", a.cnn_steps, "cnn: training steps")->capture_default_str();
}

int runTrainApp(const TrainArgs& a, std::ostream& out) {
  if (a.detector == "trees") return trainTrees(a, out);
  if (a.detector == "cnn") return trainCnn(a, out);
  throw ConfigError("laflector-train: unknown --detector '" + a.detector + "' (known: trees, cnn)");
}

int trainTrees(const TrainArgs& a, std::ostream& out) {
  if (a.out.empty()) requireBuildTree("laflector-train without --out (it rewrites the shipped model)");
  std::vector<Sample> all;
  std::ostringstream listing;
  std::map<std::string, std::pair<std::size_t, std::size_t>> per_source;  // positives, negatives
  auto add = [&](std::vector<Sample> v) {
    for (auto& s : v) {
      auto& c = per_source[s.source];
      (s.label ? c.first : c.second)++;
      all.push_back(std::move(s));
    }
  };
  auto data = [&](const std::string& rel) {
    const std::string p = a.data_dir + "/" + rel;
    if (!std::filesystem::exists(p)) throw InputError(p + ": not found (set --data to the recordings folder, or --no-real)");
    return p;
  };
  if (a.real) {
    const auto train = eval::SplitSelection::kTrain;
    for (const char* side : {"front", "back"})
      add(legLabelSamples(data("ros1/two_lasers_walkers.bag"),
                          data(std::string("labels/two_lasers_walkers_") + side + "_legs.csv"), train, a.data));
    add(followedPersonSamples(data("ros1/person_following_outdoor.bag.zip"), data("labels/person_following_outdoor_gt.csv"),
                              train, a.data));
    for (const char* rec : {"ros1/stationary_legs_2to4_people.bag", "ros1/stationary_populated_1.bag",
                            "ros1/stationary_populated_2.bag", "ros1/stationary_populated_3.bag",
                            "ros1/corridor_sick_walkers.bag"})
      add(staticNegativeSamples(data(rec), a.data));
  }
  for (const auto& sc : a.sim_scenarios)
    if (!sc.empty()) add(simulatedSamples(sc, 1, a.data));
  std::vector<detection::ClusterFeatures> x;
  std::vector<int> y;
  for (const auto& s : all) x.push_back(s.features), y.push_back(s.label);
  const std::string path = a.out.empty() ? detection::defaultModelPath("trees") : a.out;
  const auto summary = detection::trainTreesModel(x, y, a.trees, path);
  listing << "# laflector-train --detector trees: training data (clusters of the no-background front end)\n"
          << "# source, positives, negatives\n";
  for (const auto& [src, c] : per_source) listing << src << ", " << c.first << ", " << c.second << "\n";
  listing << "# total " << summary.samples << " samples (" << summary.positives << " positive, " << summary.negatives
          << " negative); forest " << a.trees.max_trees << " trees, depth " << a.trees.max_depth << ", min samples "
          << a.trees.min_sample_count << ", seed "
          << a.trees.seed << "; training error " << summary.train_error << "\n";
  out << listing.str() << "laflector-train: wrote " << path << "\n";
  if (!a.listing.empty()) {
    std::ofstream f(a.listing);
    if (!(f << listing.str())) throw InputError(a.listing + ": cannot write");
  }
  return 0;
}

}  // namespace laflector::training
