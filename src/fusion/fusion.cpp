#include <algorithm>
#include <cmath>

#include "fusion/site_frame.h"
#include "fusion/visibility_oracles.h"

namespace laflector::fusion {

using tracking::Visibility;

tracking::Measurement toSiteFrame(const detection::Detection& d, const geometry::Pose2& T, int sensor_index) {
  tracking::Measurement m;
  m.z_m = T * d.position_m;
  m.R_m2 = T.rotateCovariance(d.covariance);
  m.sensor = sensor_index;
  m.likelihood = d.likelihood;
  m.by_shape = d.off_reference;
  m.attached = d.attached;
  if (d.attached) m.attached_to_m = T * d.attached_to_m;
  return m;
}

tracking::MeasurementBatch toSiteFrame(const detection::SensorDetections& dets, const geometry::Pose2& T,
                                       int sensor_index) {
  tracking::MeasurementBatch b;
  b.stamp_ns = dets.stamp_ns;
  b.sensors = {sensor_index};
  b.measurements.reserve(dets.detections.size());
  for (const auto& d : dets.detections) b.measurements.push_back(toSiteFrame(d, T, sensor_index));
  return b;
}

ScanVisibility::ScanVisibility(std::vector<geometry::Pose2> T_site_sensor, VisibilityOptions options)
    : options_(options) {
  for (const auto& T : T_site_sensor) T_sensor_site_.push_back(T.inverse());
  scans_.resize(T_sensor_site_.size());
  person_beams_.resize(T_sensor_site_.size());
}

void ScanVisibility::setScan(int sensor, std::shared_ptr<const sensors::Scan> scan,
                             std::shared_ptr<const std::vector<uint8_t>> person_beams) {
  if (sensor < 0 || sensor >= static_cast<int>(scans_.size())) return;
  if (person_beams && scan && person_beams->size() != scan->size()) person_beams = nullptr;
  scans_[sensor] = std::move(scan);
  person_beams_[sensor] = std::move(person_beams);
}

void ScanVisibility::setPose(int sensor, const geometry::Pose2& T_site_sensor) {
  if (sensor < 0 || sensor >= static_cast<int>(T_sensor_site_.size())) return;
  T_sensor_site_[static_cast<std::size_t>(sensor)] = T_site_sensor.inverse();
}

Visibility ScanVisibility::query(int sensor, const Eigen::Vector2d& p_site, const std::vector<Eigen::Vector2d>&,
                                 int) const {
  if (sensor < 0 || sensor >= static_cast<int>(scans_.size()) || !scans_[sensor]) return Visibility::kUnknown;
  const sensors::Scan& s = *scans_[sensor];
  if (s.size() < 2 || s.angle_increment_rad == 0.0f) return Visibility::kUnknown;
  const Eigen::Vector2d p = T_sensor_site_[sensor] * p_site;
  const double r = p.norm();
  if (r < 1e-3 || (s.range_max_m > 0 && r > s.range_max_m)) return Visibility::kOutOfView;
  const double inc = s.angle_increment_rad;
  const double a = std::atan2(p.y(), p.x());
  // Beam index of the bearing, trying the angle and its 2*pi aliases
  // (scans may start anywhere and run either way).
  double fi = -1.0;
  for (double k : {0.0, 2.0 * geometry::kPi, -2.0 * geometry::kPi}) {
    const double f = (a + k - s.angle_min_rad) / inc;
    if (f >= -0.5 && f <= static_cast<double>(s.size()) - 0.5) {
      fi = f;
      break;
    }
  }
  if (fi < 0.0) return Visibility::kOutOfView;
  const double half = std::atan2(options_.person_radius_m, r);
  const int span = std::max(0, static_cast<int>(std::floor(half / std::abs(inc))));
  const int c = static_cast<int>(std::lround(fi));
  const int lo = std::max(0, c - span), hi = std::min(static_cast<int>(s.size()) - 1, c + span);
  const std::vector<uint8_t>* person = person_beams_[sensor].get();
  bool hits_it = false, hits_static = false, in_front = false;
  int beams = 0;
  for (int i = lo; i <= hi; ++i) {
    ++beams;
    const sensors::BeamClass bc = s.beamClass(static_cast<std::size_t>(i));
    if (bc != sensors::BeamClass::kReturn) continue;  // no return: passed beyond (free)
    const double ri = s.ranges_m[static_cast<std::size_t>(i)];
    if (std::abs(ri - r) <= options_.range_margin_m) {
      if (!person || (*person)[static_cast<std::size_t>(i)]) hits_it = true;
      else hits_static = true;
    } else if (ri < r - options_.range_margin_m) in_front = true;
  }
  if (beams == 0) return Visibility::kOutOfView;
  if (hits_it) return Visibility::kOccupied;
  if (in_front) return Visibility::kOccluded;
  (void)hits_static;  // on static structure only: nobody can be there
  return Visibility::kFree;
}

GeometricVisibility::GeometricVisibility(std::vector<SensorGeometry> sensors,
                                         std::function<bool(const Eigen::Vector2d&, const Eigen::Vector2d&)> blocked,
                                         VisibilityOptions options)
    : sensors_(std::move(sensors)), blocked_(std::move(blocked)), options_(options) {}

Visibility GeometricVisibility::query(int sensor, const Eigen::Vector2d& p_site,
                                      const std::vector<Eigen::Vector2d>& targets, int self) const {
  if (sensor < 0 || sensor >= static_cast<int>(sensors_.size())) return Visibility::kUnknown;
  const SensorGeometry& g = sensors_[sensor];
  const Eigen::Vector2d p = g.T_site_sensor.inverse() * p_site;
  const double r = p.norm();
  if (r > g.range_max_m) return Visibility::kOutOfView;
  const double a = std::atan2(p.y(), p.x());
  const double lo = std::min(g.angle_min_rad, g.angle_max_rad), hi = std::max(g.angle_min_rad, g.angle_max_rad);
  bool in_fov = false;
  for (double k : {0.0, 2.0 * geometry::kPi, -2.0 * geometry::kPi})
    if (a + k >= lo && a + k <= hi) in_fov = true;
  if (!in_fov) return Visibility::kOutOfView;
  const Eigen::Vector2d o = g.T_site_sensor.translation();
  // Another target on the line of sight (a disc of person_radius_m).
  const Eigen::Vector2d d = p_site - o;
  const double len2 = d.squaredNorm();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (static_cast<int>(i) == self) continue;
    const double t = (targets[i] - o).dot(d) / len2;
    if (t <= 0.0 || t >= 1.0) continue;
    if ((o + t * d - targets[i]).norm() < options_.person_radius_m &&
        (targets[i] - p_site).norm() > 2.0 * options_.person_radius_m)
      return Visibility::kOccluded;
  }
  if (blocked_ && blocked_(o, p_site)) return Visibility::kOccluded;
  return Visibility::kFree;
}

}  // namespace laflector::fusion
