#pragma once
/// @file A ScanSource that reads another one ahead on a thread of its own
/// (laflector-tracker --threads >= 2: decoding overlaps tracking). The scans,
/// their progress() and an error the reader throws come out in the order
/// the wrapped source gave them, so a run reads exactly what it would read
/// directly.

#include <atomic>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/bounded_queue.h"
#include "sensors/scan_source.h"

namespace laflector::tracker_app {

class PrefetchSource : public sensors::ScanSource {
 public:
  /// Starts reading `inner` at once; at most `batches` batches of `batch`
  /// scans are held ahead.
  explicit PrefetchSource(std::unique_ptr<sensors::ScanSource> inner, std::size_t batch = 64,
                          std::size_t batches = 8);
  ~PrefetchSource() override;
  PrefetchSource(const PrefetchSource&) = delete;
  PrefetchSource& operator=(const PrefetchSource&) = delete;

  bool next(sensors::Scan& out) override;
  std::string describe() const override { return describe_; }
  std::vector<sensors::TopicInfo> topics() const override { return topics_; }
  double progress() const override { return progress_; }

 private:
  struct Batch {
    std::vector<sensors::Scan> scans;
    std::vector<double> progress;  ///< inner->progress() after each scan
    bool end = false;              ///< the inner source ended (or threw) after these
    std::exception_ptr error;
  };
  void read();
  std::unique_ptr<sensors::ScanSource> inner_;
  std::string describe_;
  std::vector<sensors::TopicInfo> topics_;
  std::size_t batch_size_;
  BoundedQueue<Batch> queue_;
  std::thread thread_;
  Batch current_;
  std::size_t at_ = 0;
  bool ended_ = false;
  double progress_ = 0.0;
};

}  // namespace laflector::tracker_app
