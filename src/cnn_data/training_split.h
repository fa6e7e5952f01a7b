#pragma once
/// @file The held-apart split of the labelled recordings, fixed for every
/// learned detector (the same rule helper trees' detection/training_split.h
/// implements):
/// - two_lasers_walkers.bag: the first 60 % of the labelled time span (both
///   lasers' labels together) train, the last 40 % test;
/// - person_following_outdoor.bag.zip: the first 50 % of the labelled scans
///   by stamp train, the last 50 % test;
/// - simulated scenes: train only.

#include <cstdint>
#include <vector>

namespace laflector::cnn_data {

/// Scans stamped before cut_ns train, the rest test.
struct TimeSplit {
  int64_t cut_ns = 0;
  bool isTrain(int64_t stamp_ns) const { return stamp_ns < cut_ns; }
};

/// cut = first + fraction * (last - first) of the stamps.
TimeSplit splitLabelledSpan(std::vector<int64_t> stamps, double train_fraction);
/// cut = the stamp of the first scan after the first fraction of the
/// distinct stamps (sorted).
TimeSplit splitLabelledScans(std::vector<int64_t> stamps, double train_fraction);

}  // namespace laflector::cnn_data
