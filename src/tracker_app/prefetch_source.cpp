#include "tracker_app/prefetch_source.h"

namespace laflector::tracker_app {

PrefetchSource::PrefetchSource(std::unique_ptr<sensors::ScanSource> inner, std::size_t batch, std::size_t batches)
    : inner_(std::move(inner)),
      describe_(inner_->describe()),
      topics_(inner_->topics()),
      batch_size_(batch > 0 ? batch : 1),
      queue_(batches) {
  skips_ = inner_->skips();
  progress_ = inner_->progress();
  thread_ = std::thread([this] { read(); });
}

PrefetchSource::~PrefetchSource() {
  queue_.close();  // a reader waiting for room gives up
  thread_.join();
}

void PrefetchSource::read() {
  for (;;) {
    Batch b;
    b.scans.reserve(batch_size_);
    try {
      sensors::Scan scan;
      while (b.scans.size() < batch_size_) {
        if (!inner_->next(scan)) {
          b.end = true;
          break;
        }
        b.scans.push_back(std::move(scan));
        b.progress.push_back(inner_->progress());
      }
    } catch (...) {
      b.error = std::current_exception();
      b.end = true;
    }
    const bool end = b.end;
    if (!queue_.push(std::move(b)) || end) return;
  }
}

bool PrefetchSource::next(sensors::Scan& out) {
  while (at_ >= current_.scans.size()) {
    if (ended_) return false;
    if (current_.end) {
      // The reader has stopped: its skips are final.
      ended_ = true;
      skips_ = inner_->skips();
      topic_skips_ = inner_->skipsByTopic();
      if (current_.error) std::rethrow_exception(current_.error);
      return false;
    }
    if (!queue_.pop(current_)) {
      ended_ = true;
      return false;
    }
    at_ = 0;
  }
  out = std::move(current_.scans[at_]);
  progress_ = current_.progress[at_];
  ++at_;
  return true;
}

}  // namespace laflector::tracker_app
