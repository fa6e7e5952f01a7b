// laflector-train --detector cnn: the hook for the occupancy-image network
// (export of its training data and the call of its training script).
#include "common/error.h"
#include "training/train_app.h"

namespace laflector::training {

int trainCnn(const TrainArgs&, std::ostream&) {
  throw ConfigError("laflector-train: --detector cnn is not available in this build (only trees)");
}

}  // namespace laflector::training
