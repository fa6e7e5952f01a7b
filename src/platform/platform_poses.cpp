#include "platform/platform_poses.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/error.h"
#include "common/time.h"

namespace laflector::platform {

namespace {
std::string stripSlash(std::string s) {
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  return s;
}
}  // namespace

std::string platformFrame(const site::Site& site, const sensors::OdometryLog& log) {
  if (site.platform && !site.platform->base_frame.empty()) return stripSlash(site.platform->base_frame);
  if (!log.samples.empty() && !log.samples.front().child_frame_id.empty()) return log.samples.front().child_frame_id;
  return "base_link";
}

std::vector<geometry::Pose2> resolveMounts(const site::Site& site, const sensors::OdometryLog& log,
                                           std::vector<std::string>* notes) {
  std::vector<geometry::Pose2> mounts;
  const std::string base = platformFrame(site, log);
  for (const auto& s : site.sensors) {
    if (s.pose) {
      mounts.push_back(*s.pose);
      continue;
    }
    std::string frame;
    for (const auto& [topic, f] : log.scan_frames)
      if (stripSlash(topic) == stripSlash(s.topic)) frame = f;
    std::optional<geometry::Pose2> T;
    if (!frame.empty()) T = sensors::lookupStatic(log.static_transforms, base, frame);
    if (T) {
      mounts.push_back(*T);
      if (notes)
        notes->push_back("sensor " + s.name + ": mount from the recording's static transforms " + base + " -> " +
                         frame + " (x " + std::to_string(T->x) + " m, y " + std::to_string(T->y) + " m, yaw " +
                         std::to_string(geometry::radToDeg(T->yaw)) + " deg)");
    } else {
      mounts.emplace_back();
      if (notes)
        notes->push_back("sensor " + s.name + ": no pose: in the site and no static transform " + base + " -> " +
                         (frame.empty() ? std::string("its frame") : frame) +
                         " in the recording: mounted at the platform's origin");
    }
  }
  return mounts;
}

std::unique_ptr<PoseProvider> makeRecordingProvider(const site::Site& site, const sensors::OdometryLog& log,
                                                    const PlatformRunOptions& options) {
  const site::PlatformConfig pc = site.platform.value_or(site::PlatformConfig());
  std::unique_ptr<OdometryPoseProvider> odo;
  if (!pc.odometry.empty()) {
    odo = std::make_unique<OdometryPoseProvider>(options.odometry, pc.initial_pose,
                                                 "wheel odometry (" + log.source + "), interpolated");
    for (const auto& s : log.samples) odo->addOdometry(s);
  }
  switch (pc.ego_motion) {
    case site::EgoMotion::kParked: break;
    case site::EgoMotion::kOdometry: return odo;
    case site::EgoMotion::kScanMatching:
      return std::make_unique<ScanMatchingPoseProvider>(options.scan_matching, pc.initial_pose, std::move(odo));
    case site::EgoMotion::kMap: {
      if (site.map.empty())
        throw ConfigError(site.source_path + ": platform: ego_motion: map needs the site key 'map:' (a .gridmap.gz or map_server map.yaml)");
      namespace fs = std::filesystem;
      fs::path mp(site.map);
      if (mp.is_relative() && !site.source_path.empty()) mp = fs::path(site.source_path).parent_path() / mp;
      const mapping::StaticMap map = mapping::StaticMap::load(mp.lexically_normal().string());
      std::unique_ptr<PoseProvider> motion;
      if (odo) motion = std::move(odo);
      else motion = std::make_unique<ScanMatchingPoseProvider>(options.scan_matching, pc.initial_pose, nullptr);
      return std::make_unique<MapLocalizationProvider>(map, options.localization, pc.initial_pose, std::move(motion));
    }
  }
  return std::make_unique<FixedPoseProvider>(pc.initial_pose.value_or(geometry::Pose2()));
}

PlatformPoser::PlatformPoser(std::vector<geometry::Pose2> mounts, std::unique_ptr<PoseProvider> provider)
    : mounts_(std::move(mounts)), provider_(std::move(provider)) {}

std::optional<geometry::Pose2> PlatformPoser::place(int sensor, const sensors::Scan& scan) {
  if (sensor < 0 || sensor >= static_cast<int>(mounts_.size())) return std::nullopt;
  const geometry::Pose2& mount = mounts_[static_cast<std::size_t>(sensor)];
  provider_->addScan(sensor, scan, mount);
  last_ = provider_->poseAt(scan.stamp_ns);
  if (!last_.usable()) {
    ++no_pose_;
    return std::nullopt;
  }
  ++placed_;
  const geometry::Pose2& T = last_.T_site_platform;
  // A platform at the site origin places its sensors at exactly their mounts
  // (a parked platform gives bit for bit the static site's tracks).
  if (T.x == 0.0 && T.y == 0.0 && T.yaw == 0.0) return mount;
  return T * mount;
}

std::string EgoMotionWatch::add(const PlatformPose& p) {
  const bool poor = p.status == PoseStatus::kPoor;
  std::string say;
  char t[64];
  std::snprintf(t, sizeof t, "%.3f", nsToSeconds(p.stamp_ns));
  if (poor) {
    ++poor_scans_;
    if (poor_) poor_ns_ += std::max<int64_t>(0, p.stamp_ns - last_ns_);
  }
  if (poor && !poor_) {
    ++spells_;
    since_ns_ = p.stamp_ns;
    say = std::string("ego-motion poor since t=") + t +
          ": no trusted scan match; the platform pose is the motion prior's guess (tracks are in the "
          "platform's frame, their predictions widened by its unknown motion; nothing is learnt as static)";
  } else if (!poor && poor_) {
    char d[32];
    std::snprintf(d, sizeof d, "%.1f", nsToSeconds(p.stamp_ns - since_ns_));
    say = std::string("ego-motion measured again at t=") + t + " after " + d + " s poor";
  }
  poor_ = poor;
  last_ns_ = p.stamp_ns;
  return say;
}

double EgoMotionWatch::poorSeconds() const { return nsToSeconds(poor_ns_); }

PlatformPosesCsv::PlatformPosesCsv(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw InputError(path + ": cannot create the platform poses CSV (" + std::strerror(errno) + ")");
  std::fputs("t,x,y,yaw_rad\n", f_);
}

PlatformPosesCsv::~PlatformPosesCsv() {
  if (f_) std::fclose(f_);
}

void PlatformPosesCsv::write(int64_t stamp_ns, const geometry::Pose2& T) {
  if (!f_) return;
  std::fprintf(f_, "%.6f,%.4f,%.4f,%.6f\n", nsToSeconds(stamp_ns), T.x, T.y, T.yaw);
  ++rows_;
}

void PlatformPosesCsv::close() {
  if (!f_) return;
  const bool bad = std::ferror(f_) != 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (bad || !closed) throw InputError(path_ + ": writing the platform poses CSV failed");
}

}  // namespace laflector::platform
