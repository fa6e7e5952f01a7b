#pragma once
// A ScanSource over scans held in memory (a simulator's output), for the
// tracker_sim tests that run the offline job without writing a recording.
#include <cstddef>
#include <string>
#include <vector>

#include "sensors/scan_source.h"

namespace laflector::tracker_app {

class VectorSource : public sensors::ScanSource {
 public:
  explicit VectorSource(const std::vector<sensors::Scan>& scans) : scans_(scans) {}
  bool next(sensors::Scan& out) override {
    if (k_ >= scans_.size()) return false;
    out = scans_[k_++];
    return true;
  }
  std::string describe() const override { return "simulated scans"; }

 private:
  const std::vector<sensors::Scan>& scans_;
  std::size_t k_ = 0;
};

}  // namespace laflector::tracker_app
