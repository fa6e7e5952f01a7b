#pragma once
/// @file The fixed train/test split of the labelled real recordings, shared by
/// every learned detector (trees, cnn), laflector-train and laflector-eval,
/// so no detector is ever scored on scans it was trained on.
///
/// | labels | recording | rule |
/// |---|---|---|
/// | two_lasers_walkers_front_legs.csv, two_lasers_walkers_back_legs.csv | ros1/two_lasers_walkers.bag | label stamps in the first 60 % of the labelled time span (first to last label stamp) train, the rest test |
/// | person_following_outdoor_gt.csv | ros1/person_following_outdoor.bag.zip | the first 50 % of labelled scans by stamp train, the rest test |
///
/// A scan belongs to the part its stamp falls in: train when stamp_ns <
/// testStartNs, test otherwise (also scans between two label stamps, and
/// unlabelled scans after the first test stamp). The label stamps are the
/// scans' header stamps (the scan-stamp clock of laflector-detect).

#include <cstdint>
#include <string>
#include <vector>

namespace laflector::eval {

enum class SplitPart { kTrain, kTest };
enum class SplitBy {
  kTimeSpan,   ///< boundary at first + fraction * (last - first)
  kScanCount,  ///< boundary at the stamp of labelled scan floor(fraction * N) (sorted)
};

struct HeldApartSplit {
  std::string label_file;  ///< file name in ../shared/data/labels/
  std::string recording;   ///< path below ../shared/data/
  SplitBy by = SplitBy::kTimeSpan;
  double train_fraction = 0.5;
};

/// Every split above.
const std::vector<HeldApartSplit>& heldApartSplits();
/// The split of a label file, matched by its file name (any folder); nullptr
/// when the file has none.
const HeldApartSplit* heldApartSplitFor(const std::string& label_path);

/// First stamp of the test part from the label stamps (any order, repeats
/// allowed). Throws InputError on an empty list.
int64_t testStartNs(std::vector<int64_t> label_stamps_ns, SplitBy by, double train_fraction);

inline SplitPart splitPartOf(int64_t stamp_ns, int64_t test_start_ns) {
  return stamp_ns < test_start_ns ? SplitPart::kTrain : SplitPart::kTest;
}

/// "train" / "test" / "all" (all = no split) for flags; throws ConfigError otherwise.
enum class SplitSelection { kAll, kTrain, kTest };
SplitSelection parseSplitSelection(const std::string& text);

}  // namespace laflector::eval
