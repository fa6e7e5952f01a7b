/// @file ScanSource over a ROS 1 bag: LaserScan connections of any topic, in
/// record-time order through the bag's index.

#include <map>
#include <memory>
#include <set>

#include "common/error.h"
#include "sensors/byte_io.h"
#include "sensors/recording_sources.h"
#include "sensors/ros1_bag.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/scan_hygiene.h"
#include "sensors/zip_reader.h"
#include "site/site.h"

namespace laflector::sensors {
namespace {

bool isZip(const uint8_t* d, std::size_t n) { return n >= 4 && d[0] == 'P' && d[1] == 'K' && d[2] == 3 && d[3] == 4; }

class Ros1BagSource : public ScanSource {
 public:
  Ros1BagSource(std::unique_ptr<detail::MappedFile> file, std::vector<uint8_t> bytes, const std::string& path,
                const SourceOptions& options)
      : file_(std::move(file)), bytes_(std::move(bytes)), path_(path), hygiene_(options.clock) {
    skips_ = SkipCounter(path);
    skips_.setQuiet(options.quiet);
    const uint8_t* data = file_ ? file_->data() : bytes_.data();
    std::size_t size = file_ ? file_->size() : bytes_.size();
    std::string bag_name = path;
    if (isZip(data, size)) {
      UnzipResult z = unzipEntry(data, size, path, ".bag");
      if (!z.problem.empty()) {
        skips_.skip(skip_reason::kTruncated, path + ": " + z.entry_name + ": " + z.problem +
                                                 "; reading the part that could be inflated");
      }
      bytes_ = std::move(z.bytes);
      file_.reset();
      data = bytes_.data();
      size = bytes_.size();
      bag_name = path + ":" + z.entry_name;
      zipped_ = true;
    }
    bag_ = std::make_unique<ros1::Bag>(data, size, bag_name, skips_);

    std::map<std::string, int64_t> counts;
    std::vector<std::string> scan_topics;
    for (const auto& [id, c] : bag_->connections()) {
      if (c.type == kRos1LaserScanType && !counts.count(c.topic)) {
        counts[c.topic] = 0;
        scan_topics.push_back(c.topic);
      }
    }
    const std::set<std::string> selected = selectTopics(scan_topics, options.topics, "ROS 1 bag " + path);
    std::set<uint32_t> conns;
    for (const auto& [id, c] : bag_->connections()) {
      if (c.type == kRos1LaserScanType && selected.count(c.topic)) conns.insert(id);
    }
    for (const auto& m : bag_->messages()) {
      const auto it = bag_->connections().find(m.conn);
      if (it != bag_->connections().end() && it->second.type == kRos1LaserScanType) ++counts[it->second.topic];
      if (conns.count(m.conn)) selected_.push_back(m);
    }
    for (const auto& t : scan_topics) topics_.push_back({t, kRos1LaserScanType, counts[t]});
    if (file_) file_->forget(0, file_->size());  // the index is read: resident memory back to nothing
  }

  bool next(Scan& out) override {
    // Messages come in record-time order through the index, mostly (not
    // always) in file order: the whole map is given back now and then, and
    // what is read again maps back from the page cache. Resident memory
    // stays bounded however long the bag.
    if (file_ && i_ % kForgetEvery == kForgetEvery - 1) file_->forget(0, file_->size());
    while (i_ < selected_.size()) {
      const ros1::MessageRef& m = selected_[i_++];
      const ros1::Connection& c = bag_->connections().at(m.conn);
      const std::string where = "topic " + c.topic + " message at " + std::to_string(m.time_ns) + " ns";
      const uint8_t* data = nullptr;
      std::size_t size = 0;
      std::string error;
      if (!bag_->messageData(m, data, size, error)) {
        skipTopic(c.topic, skip_reason::kCorruptChunk, where + ": " + error);
        continue;
      }
      if (!decodeRos1LaserScan(data, size, out, extras_, error)) {
        skipTopic(c.topic, skip_reason::kMalformed, where + ": " + error);
        continue;
      }
      out.topic = c.topic;
      out.sensor = site::sensorNameFromTopic(c.topic);
      out.record_stamp_ns = m.time_ns;
      std::string reason, detail;
      if (!hygiene_.accept(out, reason, detail)) {
        skipTopic(c.topic, reason, where + ": " + detail);
        continue;
      }
      return true;
    }
    return false;
  }

  std::string describe() const override { return std::string("ROS 1 bag ") + (zipped_ ? "(zipped) " : "") + path_; }
  std::vector<TopicInfo> topics() const override { return topics_; }
  double progress() const override {
    return selected_.empty() ? 1.0 : static_cast<double>(i_) / static_cast<double>(selected_.size());
  }

 private:
  std::unique_ptr<detail::MappedFile> file_;
  std::vector<uint8_t> bytes_;
  std::string path_;
  bool zipped_ = false;
  std::unique_ptr<ros1::Bag> bag_;
  std::vector<ros1::MessageRef> selected_;
  std::vector<TopicInfo> topics_;
  std::size_t i_ = 0;
  static constexpr std::size_t kForgetEvery = 4096;
  ScanHygiene hygiene_;
  LaserScanExtras extras_;
};

}  // namespace

std::unique_ptr<ScanSource> openRos1Bag(const std::string& path, const SourceOptions& options) {
  return std::make_unique<Ros1BagSource>(std::make_unique<detail::MappedFile>(path), std::vector<uint8_t>(),
                                         path, options);
}

std::unique_ptr<ScanSource> openRos1BagBuffer(std::vector<uint8_t> bytes, const std::string& name,
                                              const SourceOptions& options) {
  return std::make_unique<Ros1BagSource>(nullptr, std::move(bytes), name, options);
}

}  // namespace laflector::sensors
