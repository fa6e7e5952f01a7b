#include "sim_calibration.h"

#include <cmath>
#include <map>
#include <string>

namespace laflector::calibration::simtest {

Eigen::Vector2d freePoint(sim::Rng& r, const sim::World& w, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                          double margin) {
  Eigen::Vector2d p = 0.5 * (lo + hi);
  for (int i = 0; i < 500; ++i) {
    p = {r.uniform(lo.x(), hi.x()), r.uniform(lo.y(), hi.y())};
    if (w.clearance(p) >= margin) return p;
  }
  return p;
}

SimRecordings recordingsOf(const sim::Scenario& sc, const sim::SimOutput& out) {
  std::map<std::string, SensorRecording> by;
  for (const auto& s : out.scans) {
    auto& rec = by[s.sensor];
    rec.sensor = s.sensor;
    rec.scans.push_back(s);
  }
  SimRecordings r;
  for (const auto& spec : sc.sensors) {
    r.recordings.push_back(std::move(by[spec.name]));
    r.truth.push_back(spec.pose);
  }
  return r;
}

PoseError relativeError(const std::vector<geometry::Pose2>& est, const std::vector<geometry::Pose2>& truth,
                        std::size_t i) {
  const geometry::Pose2 e = est[0].inverse() * est[i];
  const geometry::Pose2 t = truth[0].inverse() * truth[i];
  return {std::hypot(e.x - t.x, e.y - t.y), std::abs(geometry::radToDeg(geometry::wrapAngle(e.yaw - t.yaw)))};
}

}  // namespace laflector::calibration::simtest
