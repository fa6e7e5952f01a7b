/// @file MRPT rawlog reader (ScanSource) and writer, inside liblaflector_mrpt.so.

#include "mrpt_module/rawlog_impl.h"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/registerAllClasses.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/obs/registerAllClasses.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "common/error.h"
#include "sensors/odometry.h"
#include "sensors/recording_sources.h"
#include "sensors/scan_hygiene.h"
#include "site/site.h"

namespace laflector::sensors {
namespace {

// mrpt::Clock counts 100 ns ticks since 1601-01-01 (as Windows FILETIME).
constexpr int64_t kMrptTicksAtUnixEpoch = 116444736000000000LL;

int64_t mrptToNs(mrpt::Clock::time_point t) {
  return (t.time_since_epoch().count() - kMrptTicksAtUnixEpoch) * 100;
}
mrpt::Clock::time_point nsToMrpt(int64_t ns) {
  // Round to the nearest 100 ns tick.
  const int64_t ticks = (ns >= 0 ? ns + 50 : ns - 50) / 100;
  return mrpt::Clock::time_point(mrpt::Clock::duration(ticks + kMrptTicksAtUnixEpoch));
}

void registerMrptClasses() {
  static std::once_flag once;
  std::call_once(once, [] {
    mrpt::obs::registerAllClasses_mrpt_obs();
    mrpt::maps::registerAllClasses_mrpt_maps();
  });
}

/// MRPT's evenly spread beams -> angle_min + i * increment (see rawlog.h).
void fromMrpt(const mrpt::obs::CObservation2DRangeScan& o, Scan& s) {
  const std::size_t n = o.getScanSize();
  const double aperture = o.aperture;
  const double yaw = o.sensorPose.yaw();
  const double step = n > 1 ? aperture / static_cast<double>(n - 1) : 0.0;
  s.angle_min_rad = static_cast<float>(o.rightToLeft ? yaw - 0.5 * aperture : yaw + 0.5 * aperture);
  s.angle_increment_rad = static_cast<float>(o.rightToLeft ? step : -step);
  s.range_min_m = 0.0f;
  s.range_max_m = o.maxRange;
  s.scan_time_s = 0.0f;
  s.ranges_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float r = o.getScanRange(i);
    if (!o.getScanRangeValidity(i) && classifyBeam(r, 0.0f, o.maxRange) == BeamClass::kReturn) {
      r = std::numeric_limits<float>::quiet_NaN();
    }
    s.ranges_m[i] = r;
  }
  s.intensities.clear();
  if (o.hasIntensity()) {
    s.intensities.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.intensities[i] = static_cast<float>(o.getScanIntensity(i));
  }
  s.header_stamp_ns = mrptToNs(o.timestamp);
  s.record_stamp_ns = 0;  // a rawlog has one stamp per observation
}

/// Reads a rawlog's objects one by one (not with CRawlog's helper, which
/// hides errors as end of file), so damage is a counted skip and what came
/// before it is kept; calls `take` with the entry's number for every
/// observation, those inside sensory frames included.
void forEachObservation(const std::string& path, SkipCounter& skips,
                        const std::function<void(std::size_t, const mrpt::obs::CObservation::Ptr&)>& take) {
  mrpt::io::CFileGZInputStream f;
  if (!f.open(path)) throw InputError(path + ": cannot open the rawlog");
  auto arch = mrpt::serialization::archiveFrom(f);
  std::size_t entry = 0;
  while (!f.checkEOF()) {
    mrpt::serialization::CSerializable::Ptr object;
    const uint64_t before = f.getPosition();
    try {
      object = arch.ReadObject();
    } catch (const std::exception& e) {
      std::string what = e.what();
      const auto nl = what.find('\n');
      if (nl != std::string::npos) what = what.substr(0, nl);
      if (what.size() > 160) what = what.substr(0, 160) + "...";
      // gzip streams only know they are at the end after a read fails.
      if (f.getPosition() == before && f.checkEOF()) break;
      const bool at_end = f.checkEOF();
      skips.skip(at_end ? skip_reason::kTruncated : skip_reason::kCorruptFile,
                  path + ": rawlog entry " + std::to_string(entry) +
                      (at_end ? " is cut off by the end of the file" : " cannot be read (" + what + ")") +
                      "; the rest is lost");
      break;
    }
    ++entry;
    if (auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation>(object)) take(entry, obs);
    if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(object))
      for (const auto& o : *sf) take(entry, o);
  }
}

class RawlogSource : public ScanSource {
 public:
  RawlogSource(const std::string& path, const SourceOptions& options) : path_(path) {
    skips_ = SkipCounter(path);
    skips_.setQuiet(options.quiet);
    registerMrptClasses();
    // Rawlogs are small next to bags and have no index: read them whole, so
    // topics are known up front.
    std::vector<Scan> all;
    std::map<std::string, int64_t> counts;
    std::vector<std::string> labels;
    forEachObservation(path, skips_, [&](std::size_t, const mrpt::obs::CObservation::Ptr& o) {
      if (!o || !IS_CLASS(*o, mrpt::obs::CObservation2DRangeScan)) return;
      const auto& scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan&>(*o);
      Scan s;
      fromMrpt(scan, s);
      s.topic = scan.sensorLabel.empty() ? std::string("rawlog") : scan.sensorLabel;
      s.sensor = site::sensorNameFromTopic(s.topic);
      if (!counts.count(s.topic)) labels.push_back(s.topic);
      ++counts[s.topic];
      all.push_back(std::move(s));
    });
    const std::set<std::string> selected = selectTopics(labels, options.topics, "rawlog " + path);
    for (const auto& l : labels) topics_.push_back({l, "CObservation2DRangeScan", counts[l]});
    ScanHygiene hygiene(options.clock);
    for (auto& s : all) {
      if (!selected.count(s.topic)) continue;
      std::string reason, detail;
      const std::string where = "sensor label " + s.topic + " observation " + std::to_string(index_[s.topic]++);
      if (!hygiene.accept(s, reason, detail)) {
        skipTopic(s.topic, reason, where + ": " + detail);
        continue;
      }
      scans_.push_back(std::move(s));
    }
  }

  bool next(Scan& out) override {
    if (i_ >= scans_.size()) return false;
    out = std::move(scans_[i_++]);
    return true;
  }
  std::string describe() const override { return "MRPT rawlog " + path_; }
  std::vector<TopicInfo> topics() const override { return topics_; }
  double progress() const override {
    return scans_.empty() ? 1.0 : static_cast<double>(i_) / static_cast<double>(scans_.size());
  }

 private:
  std::string path_;
  std::vector<Scan> scans_;
  std::vector<TopicInfo> topics_;
  std::map<std::string, int64_t> index_;
  std::size_t i_ = 0;
};

}  // namespace

struct RawlogWriterImpl::Impl {
  std::string path;
  mrpt::io::CFileGZOutputStream gz;
  mrpt::io::CFileOutputStream plain;
  bool compressed = true;
  bool closed = false;
  mrpt::io::CStream& stream() { return compressed ? static_cast<mrpt::io::CStream&>(gz) : plain; }
};

RawlogWriterImpl::RawlogWriterImpl(const std::string& path, bool compress) : impl_(std::make_unique<Impl>()) {
  registerMrptClasses();
  impl_->path = path;
  impl_->compressed = compress;
  const bool ok = compress ? impl_->gz.open(path, 1) : impl_->plain.open(path, mrpt::io::OpenMode::TRUNCATE);
  if (!ok) throw Error(path + ": cannot create the rawlog");
}

RawlogWriterImpl::~RawlogWriterImpl() { close(); }

void RawlogWriterImpl::write(const Scan& s, const std::string& label) {
  if (impl_->closed) throw Error(impl_->path + ": write after close");
  const std::size_t n = s.size();
  mrpt::obs::CObservation2DRangeScan o;
  o.sensorLabel = label.empty() ? s.sensor : label;
  o.timestamp = nsToMrpt(s.stamp_ns);
  o.rightToLeft = s.angle_increment_rad > 0.0f;
  const double step = std::abs(static_cast<double>(s.angle_increment_rad));
  o.aperture = static_cast<float>(step * static_cast<double>(n > 0 ? n - 1 : 0));
  // Centre of the fan: MRPT's fan is symmetric about sensorPose's yaw.
  const double centre = s.angle_min_rad + 0.5 * static_cast<double>(s.angle_increment_rad) * (n > 0 ? n - 1.0 : 0.0);
  o.sensorPose = mrpt::poses::CPose3D(0.0, 0.0, 0.0, centre, 0.0, 0.0);
  o.maxRange = s.range_max_m;
  o.resizeScan(n);
  for (std::size_t i = 0; i < n; ++i) {
    o.setScanRange(i, s.ranges_m[i]);
    o.setScanRangeValidity(i, s.isReturn(i));
  }
  if (!s.intensities.empty() && s.intensities.size() == n) {
    o.setScanHasIntensity(true);
    for (std::size_t i = 0; i < n; ++i) o.setScanIntensity(i, static_cast<int>(std::lround(s.intensities[i])));
  }
  auto arch = mrpt::serialization::archiveFrom(impl_->stream());
  arch << o;
}

void RawlogWriterImpl::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  if (impl_->compressed) {
    impl_->gz.close();
  } else {
    impl_->plain.close();
  }
}

std::unique_ptr<ScanSource> openRawlogImpl(const std::string& path, const SourceOptions& options) {
  return std::make_unique<RawlogSource>(path, options);
}

void readRawlogOdometryImpl(const std::string& path, const OdometryReadOptions& o, OdometryLog& log) {
  registerMrptClasses();
  const bool any = o.topic.empty() || o.topic == "odometry";
  std::set<std::string> labels;
  forEachObservation(path, log.skips, [&](std::size_t entry, const mrpt::obs::CObservation::Ptr& ob) {
    if (!ob || !IS_CLASS(*ob, mrpt::obs::CObservationOdometry)) return;
    const auto& od = dynamic_cast<const mrpt::obs::CObservationOdometry&>(*ob);
    labels.insert(od.sensorLabel);
    if (!any && od.sensorLabel != o.topic) return;
    OdometrySample s;
    s.header_stamp_ns = s.record_stamp_ns = mrptToNs(od.timestamp);
    s.frame_id = "odom";
    s.child_frame_id = o.base_frame.empty() ? "base_link" : o.base_frame;
    if (!std::isfinite(od.odometry.x()) || !std::isfinite(od.odometry.y()) || !std::isfinite(od.odometry.phi())) {
      log.skips.skip(skip_reason::kMalformed, path + ": CObservationOdometry " + std::to_string(entry) + " is not finite");
      return;
    }
    s.T_odom_base = geometry::Pose2(od.odometry.x(), od.odometry.y(), od.odometry.phi());
    if (od.hasVelocities) {
      s.vx_mps = od.velocityLocal.vx;
      s.vy_mps = od.velocityLocal.vy;
      s.wz_radps = od.velocityLocal.omega;
    }
    log.samples.push_back(std::move(s));
  });
  if (log.samples.empty() && !any) {
    std::string have;
    for (const auto& l : labels) have += (have.empty() ? "" : ", ") + l;
    throw InputError("rawlog " + path + ": no CObservationOdometry labelled '" + o.topic +
                     "' (platform.odometry); odometry labels in it: " + (have.empty() ? "none" : have));
  }
  log.source = "CObservationOdometry of rawlog " + path;
}

}  // namespace laflector::sensors
