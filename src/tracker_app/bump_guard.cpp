#include "tracker_app/bump_guard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/time.h"
#include "mapping/background_model.h"

namespace laflector::tracker_app {

using calibration::BumpEvent;
using calibration::BumpState;

std::string bumpReferenceDir(const site::Site& site, const std::string& explicit_dir,
                             const std::string& background_dir) {
  namespace fs = std::filesystem;
  if (!explicit_dir.empty()) return explicit_dir;
  if (!background_dir.empty()) return background_dir;
  if (site.map.empty()) return {};
  fs::path map(site.map);
  if (map.is_relative() && !site.source_path.empty()) map = fs::path(site.source_path).parent_path() / map;
  return map.parent_path().empty() ? std::string(".") : map.parent_path().string();
}

BumpGuard::BumpGuard(const site::Site& site, calibration::BumpWatchOptions options, const std::string& dir)
    : o_(options) {
  o_.validate("bump options");
  sensors_.resize(site.sensors.size());
  for (std::size_t i = 0; i < site.sensors.size(); ++i) {
    PerSensor& p = sensors_[i];
    p.name = site.sensors[i].name;
    p.reference_path = calibration::findBackgroundFile(dir, p.name);
    if (p.reference_path.empty()) continue;
    const mapping::BackgroundModel bg = mapping::BackgroundModel::load(p.reference_path);
    p.watch = calibration::BumpWatch(calibration::staticEnvironmentFromBackground(bg), o_);
  }
}

bool BumpGuard::matchesReference(int k, const sensors::Scan& scan) const {
  if (k < 0 || k >= static_cast<int>(sensors_.size())) return true;
  const calibration::BumpWatch& w = sensors_[static_cast<std::size_t>(k)].watch;
  if (!w.hasReference()) return true;
  int64_t matched = 0, mismatched = 0;
  calibration::countBumpEvidence(w.reference().static_range_m, scan, o_.check.match_tolerance_m, matched, mismatched);
  const int64_t n = matched + mismatched;
  // One scan has fewer beams than a window: a tenth of the minimum suffices.
  if (n < std::max<int64_t>(1, o_.check.min_beams / 10)) return true;
  return static_cast<double>(mismatched) / static_cast<double>(n) <= o_.check.threshold;
}

std::vector<BumpEvent> BumpGuard::takeNewEvents() {
  std::vector<BumpEvent> out(events_.begin() + static_cast<long>(reported_), events_.end());
  reported_ = events_.size();
  return out;
}

BumpGuard::Verdict BumpGuard::add(int k, const sensors::Scan& scan, const site::Site& site) {
  Verdict v;
  if (k < 0 || k >= static_cast<int>(sensors_.size())) return v;
  PerSensor& p = sensors_[static_cast<std::size_t>(k)];
  if (!p.watch.hasReference()) return v;
  const BumpState before = p.watch.state();
  p.watch.add(scan);
  const BumpState now = p.watch.state();
  char buf[512];
  auto event = [&](BumpEvent::Kind kind, const std::string& msg) {
    BumpEvent e;
    e.kind = kind;
    e.stamp_ns = scan.stamp_ns;
    e.sensor = k;
    e.sensor_name = p.name;
    e.mismatch = p.watch.mismatch();
    e.message = msg;
    events_.push_back(e);
    return &events_.back();
  };
  if (now == BumpState::kBumped && before != BumpState::kBumped) {
    std::snprintf(buf, sizeof buf,
                  "sensor %s BUMPED at t=%.3f s: background mismatch %.2f above %.2f for %.1f s; %s%s", p.name.c_str(),
                  nsToSeconds(scan.stamp_ns), p.watch.mismatch(), o_.check.threshold, o_.hold_s,
                  o_.exclude_bumped ? "its detections are left out of tracking" : "its detections are still used",
                  o_.auto_recalibrate ? "; recalibrating it from its next scans" : "; recalibrate it");
    event(BumpEvent::Kind::kBumped, buf);
    p.collected.clear();
  } else if (before == BumpState::kBumped && now != BumpState::kBumped) {
    std::snprintf(buf, sizeof buf, "sensor %s matches its reference background again at t=%.3f s (mismatch %.2f)",
                  p.name.c_str(), nsToSeconds(scan.stamp_ns), p.watch.mismatch());
    event(BumpEvent::Kind::kCleared, buf);
    p.collected.clear();
  }
  if (now == BumpState::kBumped && o_.auto_recalibrate) {
    p.collected.push_back(scan);
    if (nsToSeconds(scan.stamp_ns - p.collected.front().stamp_ns) >= o_.recalibrate_collect_s) {
      std::vector<const calibration::StaticEnvironment*> refs;
      for (const auto& s : sensors_) refs.push_back(s.watch.hasReference() ? &s.watch.reference() : nullptr);
      const std::vector<geometry::Pose2> poses = site::sensorPoses(site);
      const calibration::InPlaceRecalibration r = calibration::recalibrateInPlace(
          refs, poses, static_cast<std::size_t>(k), {p.name, p.collected}, o_);
      const geometry::Pose2 d = poses[static_cast<std::size_t>(k)].inverse() * r.pose;
      if (r.accepted) {
        std::snprintf(buf, sizeof buf,
                      "sensor %s recalibrated in place at t=%.3f s from %.1f s of scans: moved %.1f cm, %.2f deg "
                      "(%s); back in tracking",
                      p.name.c_str(), nsToSeconds(scan.stamp_ns), o_.recalibrate_collect_s, 100.0 * std::hypot(d.x, d.y),
                      geometry::radToDeg(d.yaw), r.message.c_str());
        BumpEvent* e = event(BumpEvent::Kind::kRecalibrated, buf);
        e->old_pose = poses[static_cast<std::size_t>(k)];
        e->new_pose = r.pose;
        e->residual_rms_m = r.quality.residual_rms_m;
        p.watch.setReference(r.reference);
        ++p.recalibrations;
        v.recalibrated = true;
        v.pose = r.pose;
        v.scans = std::move(p.collected);
        p.collected.clear();
        v.use = false;  // this scan is part of the new reference; track from the next
        return v;
      }
      std::snprintf(buf, sizeof buf, "sensor %s: recalibration at t=%.3f s refused (%s); trying again", p.name.c_str(),
                    nsToSeconds(scan.stamp_ns), r.message.c_str());
      BumpEvent* e = event(BumpEvent::Kind::kRecalibrationFailed, buf);
      e->old_pose = poses[static_cast<std::size_t>(k)];
      e->new_pose = r.pose;
      e->residual_rms_m = r.quality.residual_rms_m;
      p.collected.clear();
    }
  }
  v.use = p.watch.useDetections();
  return v;
}

}  // namespace laflector::tracker_app
