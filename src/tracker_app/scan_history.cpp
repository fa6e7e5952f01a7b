#include "tracker_app/scan_history.h"

#include <algorithm>

#include "common/time.h"
#include "tracker_app/tracker_pipeline.h"

namespace laflector::tracker_app {

ScanHistory::ScanHistory(std::vector<geometry::Pose2> T_site_sensor, fusion::VisibilityOptions options, double keep_s)
    : per_sensor_(T_site_sensor.size()), keep_ns_(secondsToNs(keep_s)), vis_(std::move(T_site_sensor), options) {}

PastScan ScanHistory::of(const UpdateEvent& ev) {
  PastScan p;
  p.stamp_ns = ev.stamp_ns;
  p.sensor = ev.sensor;
  p.scan = ev.scan;
  p.person_beams = ev.person_beams;
  if (ev.T_site_sensor) p.T_site_sensor = *ev.T_site_sensor;
  return p;
}

std::size_t ScanHistory::bytesOf(const PastScan& s) {
  std::size_t n = sizeof(PastScan);
  if (s.scan) {
    const sensors::Scan& x = *s.scan;
    n += sizeof(sensors::Scan) + x.ranges_m.capacity() * sizeof(float) + x.intensities.capacity() * sizeof(float) +
         x.topic.capacity() + x.sensor.capacity();
  }
  if (s.person_beams) n += sizeof(std::vector<uint8_t>) + s.person_beams->capacity();
  return n;
}

void ScanHistory::add(const PastScan& s) {
  if (!s.scan || s.sensor < 0 || s.sensor >= static_cast<int>(per_sensor_.size())) return;
  auto& q = per_sensor_[static_cast<std::size_t>(s.sensor)];
  if (!q.empty() && s.stamp_ns < q.back().stamp_ns) return;  // out of order: the tracker applied it late
  q.push_back(s);
  ++held_;
  bytes_ += bytesOf(s);
  max_held_ = std::max(max_held_, held_);
  max_bytes_ = std::max(max_bytes_, bytes_);
  newest_ns_ = std::max(newest_ns_, s.stamp_ns);
  // Each sensor keeps its newest scan before the window too (the one in
  // force at the window's start).
  for (auto& d : per_sensor_)
    while (d.size() >= 2 && d[1].stamp_ns <= newest_ns_ - keep_ns_) {
      --held_;
      bytes_ -= bytesOf(d.front());
      d.pop_front();
    }
}

bool ScanHistory::seenThrough(int64_t stamp_ns, const Eigen::Vector2d& p_site) const {
  bool in_view = false;
  for (std::size_t s = 0; s < per_sensor_.size(); ++s) {
    const auto& q = per_sensor_[s];
    auto it = std::upper_bound(q.begin(), q.end(), stamp_ns,
                               [](int64_t t, const PastScan& p) { return t < p.stamp_ns; });
    if (it == q.begin()) continue;  // no scan of this sensor yet then
    --it;
    const int k = static_cast<int>(s);
    if (it->T_site_sensor) vis_.setPose(k, *it->T_site_sensor);
    vis_.setScan(k, it->scan, it->person_beams);
    const tracking::Visibility v = vis_.query(k, p_site, {}, -1);
    vis_.setScan(k, nullptr);
    if (v == tracking::Visibility::kOccupied || v == tracking::Visibility::kOccluded) return false;
    if (v == tracking::Visibility::kFree) in_view = true;
  }
  return in_view;
}

std::size_t ScanHistory::held() const {
  std::size_t n = 0;
  for (const auto& q : per_sensor_) n += q.size();
  return n;
}

}  // namespace laflector::tracker_app
