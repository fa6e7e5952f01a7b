// laflector-train: trains a learned person detector (trees, cnn) and saves its model.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "training/train_app.h"

int main(int argc, char** argv) {
  CLI::App app{"laflector-train"};
  laflector::training::TrainArgs args;
  laflector::training::addTrainFlags(app, args);
  CLI11_PARSE(app, argc, argv);
  try {
    return laflector::training::runTrainApp(args, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "laflector-train: " << e.what() << "\n";
    return 1;
  }
}
