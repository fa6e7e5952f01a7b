#include "cnn_data/training_split.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace laflector::cnn_data {

TimeSplit splitLabelledSpan(std::vector<int64_t> stamps, double train_fraction) {
  if (stamps.empty()) throw InputError("training split: no labelled stamps");
  const auto [lo, hi] = std::minmax_element(stamps.begin(), stamps.end());
  TimeSplit s;
  s.cut_ns = *lo + static_cast<int64_t>(std::llround(train_fraction * static_cast<double>(*hi - *lo)));
  return s;
}

TimeSplit splitLabelledScans(std::vector<int64_t> stamps, double train_fraction) {
  if (stamps.empty()) throw InputError("training split: no labelled stamps");
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  const auto k = static_cast<std::size_t>(std::floor(train_fraction * static_cast<double>(stamps.size())));
  TimeSplit s;
  s.cut_ns = k < stamps.size() ? stamps[k] : stamps.back() + 1;
  return s;
}

}  // namespace laflector::cnn_data
