/// @file ScanSource over an LCM log of laflector_lcm.scan_t events.
///
/// The event framing is parsed here over a memory map rather than with
/// lcm::LogFile, because LogFile stops at the first damaged event: this
/// reader counts the damage, resynchronises on the next sync word and keeps
/// the events after it. Each payload is decoded with the lcm-gen decoder and
/// converted with sensors::fromLcm.

#include <cstring>
#include <map>
#include <memory>
#include <regex>
#include <set>

#include "common/error.h"
#include "common/time.h"
#include "sensors/byte_io.h"
#include "sensors/lcm_log_events.h"
#include "sensors/lcm_scan_codec.h"
#include "sensors/recording_sources.h"
#include "sensors/scan_hygiene.h"
#include "site/site.h"

namespace laflector::sensors {

namespace {
uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
uint64_t be64(const uint8_t* p) { return (uint64_t{be32(p)} << 32) | be32(p + 4); }
}  // namespace

LcmLogStatus nextLcmLogEvent(const uint8_t* data, std::size_t size, std::size_t& pos, LcmLogEvent& ev,
                             std::string& problem) {
  problem.clear();
  if (pos >= size) return LcmLogStatus::kEnd;
  auto resync = [&](std::size_t from) {
    for (std::size_t p = from; p + 4 <= size; ++p) {
      if (be32(data + p) == kLcmLogSync) return p;
    }
    return size;
  };
  const std::size_t start = pos;
  if (size - pos < 4 || be32(data + pos) != kLcmLogSync) {
    pos = resync(pos + 1);
    problem = "no LCM event at byte " + std::to_string(start) + "; " +
              (pos < size ? "next event found at byte " + std::to_string(pos) : "no further events");
    return LcmLogStatus::kCorrupt;
  }
  if (size - pos < 28) {
    pos = size;
    problem = "the log ends inside the event header at byte " + std::to_string(start);
    return LcmLogStatus::kTruncated;
  }
  ev.offset = start;
  ev.eventnum = static_cast<int64_t>(be64(data + pos + 4));
  ev.timestamp = static_cast<int64_t>(be64(data + pos + 12));
  const int32_t clen = static_cast<int32_t>(be32(data + pos + 20));
  const int32_t dlen = static_cast<int32_t>(be32(data + pos + 24));
  if (clen <= 0 || clen >= 1000 || dlen < 0) {
    pos = resync(start + 1);
    problem = "event at byte " + std::to_string(start) + " has impossible lengths (channel " +
              std::to_string(clen) + ", data " + std::to_string(dlen) + ")";
    return LcmLogStatus::kCorrupt;
  }
  const std::size_t body = start + 28;
  if (size - body < static_cast<std::size_t>(clen) + static_cast<std::size_t>(dlen)) {
    pos = size;
    problem = "the log ends inside event " + std::to_string(ev.eventnum) + " at byte " + std::to_string(start);
    return LcmLogStatus::kTruncated;
  }
  ev.channel.assign(reinterpret_cast<const char*>(data + body), static_cast<std::size_t>(clen));
  ev.data = data + body + clen;
  ev.size = static_cast<std::size_t>(dlen);
  pos = body + static_cast<std::size_t>(clen) + static_cast<std::size_t>(dlen);
  return LcmLogStatus::kOk;
}

bool isScanEvent(const uint8_t* data, std::size_t size) {
  if (size < 8) return false;
  return static_cast<int64_t>(be64(data)) == laflector_lcm::scan_t::getHash();
}

namespace {

class LcmLogSource : public ScanSource {
 public:
  LcmLogSource(const std::string& path, const SourceOptions& options)
      : file_(path), path_(path), hygiene_(options.clock) {
    skips_ = SkipCounter(path);
    skips_.setQuiet(options.quiet);
    if (file_.size() < 4 || be32(file_.data()) != kLcmLogSync) {
      throw InputError(path + ": not an LCM log (no event sync word at its start)");
    }
    // First pass: channels and their scan event counts (the framing only).
    const std::regex scan_re("SCAN_.*");
    std::map<std::string, int64_t> counts;
    std::vector<std::string> scan_channels;
    std::size_t pos = 0;
    LcmLogEvent ev;
    std::string problem;
    LcmLogStatus st;
    std::size_t forgotten = 0;
    while ((st = nextLcmLogEvent(file_.data(), file_.size(), pos, ev, problem)) != LcmLogStatus::kEnd) {
      if (pos >= forgotten + kForgetBytes) {
        file_.forget(forgotten, pos);  // resident memory stays bounded however long the log
        forgotten = pos;
      }
      if (st != LcmLogStatus::kOk) continue;
      if (!counts.count(ev.channel) && (std::regex_match(ev.channel, scan_re) || isScanEvent(ev.data, ev.size))) {
        scan_channels.push_back(ev.channel);
        counts[ev.channel] = 0;
      }
      auto it = counts.find(ev.channel);
      if (it != counts.end()) ++it->second;
    }
    if (options.topics.empty()) {
      for (const auto& c : scan_channels) {
        if (std::regex_match(c, scan_re)) selected_.insert(c);
      }
    } else {
      selected_ = selectTopics(scan_channels, options.topics, "LCM log " + path);
    }
    for (const auto& c : scan_channels) topics_.push_back({c, "laflector_lcm.scan_t", counts[c]});
    file_.forget(0, file_.size());  // the first pass read it all: resident memory back to nothing
  }

  bool next(Scan& out) override {
    LcmLogEvent ev;
    std::string problem;
    if (pos_ >= forgotten_ + kForgetBytes) {
      file_.forget(forgotten_, pos_);  // read: resident memory stays bounded however long the log
      forgotten_ = pos_;
    }
    while (true) {
      const LcmLogStatus st = nextLcmLogEvent(file_.data(), file_.size(), pos_, ev, problem);
      if (st == LcmLogStatus::kEnd) return false;
      if (st == LcmLogStatus::kTruncated) {
        skips_.skip(skip_reason::kTruncated, path_ + ": " + problem);
        continue;
      }
      if (st == LcmLogStatus::kCorrupt) {
        skips_.skip(skip_reason::kCorruptFile, path_ + ": " + problem);
        continue;
      }
      if (!selected_.count(ev.channel)) continue;
      const std::string where = "channel " + ev.channel + " event " + std::to_string(ev.eventnum);
      if (!isScanEvent(ev.data, ev.size)) {
        skipTopic(ev.channel, skip_reason::kMalformedLcm, where + ": not a laflector_lcm.scan_t (fingerprint)");
        continue;
      }
      std::string error;
      if (!decodeScanT(ev.data, ev.size, msg_, error)) {
        skipTopic(ev.channel, skip_reason::kMalformedLcm, where + ": " + error);
        continue;
      }
      // fromLcm's own consistency check is repeated (and classified) by the hygiene below.
      if (!fromLcm(msg_, ev.channel, out, error) &&
          (error.rfind("nranges", 0) == 0 || error.rfind("nintensities", 0) == 0)) {
        skipTopic(ev.channel, skip_reason::kLengthMismatch, where + ": " + error);
        continue;
      }
      if (!site::isValidSensorName(out.sensor)) {
        std::string ch = ev.channel;
        if (ch.rfind("SCAN_", 0) == 0) ch = ch.substr(5);
        out.sensor = site::sensorNameFromTopic(ch);
      }
      out.record_stamp_ns = utimeToNs(ev.timestamp);
      std::string reason, detail;
      // The device's own sequence numbers are kept: their gaps show drops.
      if (!hygiene_.accept(out, reason, detail, /*assign_seq=*/false)) {
        skipTopic(ev.channel, reason, where + ": " + detail);
        continue;
      }
      return true;
    }
  }

  std::string describe() const override { return "LCM log " + path_; }
  std::vector<TopicInfo> topics() const override { return topics_; }
  double progress() const override {
    return file_.size() == 0 ? 1.0 : static_cast<double>(pos_) / static_cast<double>(file_.size());
  }

 private:
  detail::MappedFile file_;
  std::string path_;
  std::set<std::string> selected_;
  std::vector<TopicInfo> topics_;
  std::size_t pos_ = 0;
  std::size_t forgotten_ = 0;  ///< pages before it were given back (MappedFile::forget)
  static constexpr std::size_t kForgetBytes = 8u << 20;
  ScanHygiene hygiene_;
  laflector_lcm::scan_t msg_{};
};

}  // namespace

std::unique_ptr<ScanSource> openLcmLog(const std::string& path, const SourceOptions& options) {
  return std::make_unique<LcmLogSource>(path, options);
}

}  // namespace laflector::sensors
