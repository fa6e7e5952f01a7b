#include "eval/held_apart_split.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"

namespace laflector::eval {

const std::vector<HeldApartSplit>& heldApartSplits() {
  static const std::vector<HeldApartSplit> kSplits = {
      {"two_lasers_walkers_front_legs.csv", "ros1/two_lasers_walkers.bag", SplitBy::kTimeSpan, 0.6},
      {"two_lasers_walkers_back_legs.csv", "ros1/two_lasers_walkers.bag", SplitBy::kTimeSpan, 0.6},
      {"person_following_outdoor_gt.csv", "ros1/person_following_outdoor.bag.zip", SplitBy::kScanCount, 0.5},
  };
  return kSplits;
}

const HeldApartSplit* heldApartSplitFor(const std::string& label_path) {
  const std::string name = std::filesystem::path(label_path).filename().string();
  for (const auto& s : heldApartSplits())
    if (s.label_file == name) return &s;
  return nullptr;
}

int64_t testStartNs(std::vector<int64_t> stamps, SplitBy by, double train_fraction) {
  if (stamps.empty()) throw InputError("held-apart split: no label stamps");
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  const double f = std::clamp(train_fraction, 0.0, 1.0);
  if (by == SplitBy::kTimeSpan) {
    const int64_t span = stamps.back() - stamps.front();
    return stamps.front() + static_cast<int64_t>(std::llround(f * static_cast<double>(span)));
  }
  const auto k = static_cast<std::size_t>(std::floor(f * static_cast<double>(stamps.size())));
  return k >= stamps.size() ? stamps.back() + 1 : stamps[k];
}

SplitSelection parseSplitSelection(const std::string& text) {
  if (text == "all") return SplitSelection::kAll;
  if (text == "train") return SplitSelection::kTrain;
  if (text == "test") return SplitSelection::kTest;
  throw ConfigError("split part '" + text + "': expected train, test or all");
}

}  // namespace laflector::eval
