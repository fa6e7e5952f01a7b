#include "calibration/static_environment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "common/error.h"

namespace laflector::calibration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool sameLayout(const sensors::Scan& a, const sensors::Scan& b) {
  return a.size() == b.size() && std::abs(a.angle_min_rad - b.angle_min_rad) < 1e-5f &&
         std::abs(a.angle_increment_rad - b.angle_increment_rad) < 1e-7f;
}

}  // namespace

int StaticEnvironment::beamAt(double bearing_rad) const {
  if (static_range_m.empty() || angle_increment_rad == 0.0) return -1;
  const double two_pi = 2.0 * 3.14159265358979323846;
  // Angle from the first beam, in the scan's direction of rotation, in [0, 2pi)
  // (less half a beam, so the first beam's own half-width counts).
  const double half = 0.5 * std::abs(angle_increment_rad);
  double rel = std::fmod(bearing_rad - angle_min_rad, two_pi);
  if (angle_increment_rad > 0) {
    if (rel < -half) rel += two_pi;
    if (rel >= two_pi - half) rel -= two_pi;
  } else {
    if (rel > half) rel -= two_pi;
    if (rel <= -two_pi + half) rel += two_pi;
  }
  const long idx = std::lround(rel / angle_increment_rad);
  if (idx < 0 || idx >= static_cast<long>(beams())) return -1;
  return static_cast<int>(idx);
}

double StaticEnvironment::staticRangeAt(double bearing_rad) const {
  const int b = beamAt(bearing_rad);
  if (b < 0) return std::numeric_limits<double>::quiet_NaN();
  return static_range_m[static_cast<std::size_t>(b)];
}

double StaticEnvironment::freeRangeAt(double bearing_rad) const {
  const int b = beamAt(bearing_rad);
  if (b < 0) return std::numeric_limits<double>::quiet_NaN();
  const double r = static_range_m[static_cast<std::size_t>(b)];
  if (std::isfinite(r)) return r;
  if (static_cast<std::size_t>(b) < open_beam.size() && open_beam[static_cast<std::size_t>(b)]) return open_range_m;
  return r;
}

StaticEnvironment buildStaticEnvironment(const std::vector<sensors::Scan>& scans,
                                         const StaticEnvironmentOptions& o) {
  if (scans.empty()) throw InputError("static environment: no scans");
  const sensors::Scan& first = scans.front();
  StaticEnvironment env;
  env.sensor = first.sensor;
  env.angle_min_rad = first.angle_min_rad;
  env.angle_increment_rad = first.angle_increment_rad;
  const std::size_t n = first.size();
  std::vector<std::vector<float>> per_beam(n);
  std::vector<int> nothing(n, 0);  // no return, or one beyond max_range_m
  for (const auto& s : scans) {
    if (!sameLayout(s, first)) continue;
    ++env.scans_used;
    for (std::size_t i = 0; i < n; ++i) {
      const sensors::BeamClass c = s.beamClass(i);
      if (c == sensors::BeamClass::kReturn && s.ranges_m[i] <= o.max_range_m) {
        per_beam[i].push_back(s.ranges_m[i]);
      } else if (c != sensors::BeamClass::kInvalid) {
        ++nothing[i];
      }
    }
  }
  if (env.scans_used == 0 || n == 0) throw InputError("static environment of '" + first.sensor + "': no usable scan");

  env.static_range_m.assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = per_beam[i];
    if (r.size() < o.min_return_fraction * env.scans_used || r.empty()) continue;
    const std::size_t k = std::min(r.size() - 1, static_cast<std::size_t>(o.static_percentile * (r.size() - 1) + 0.5));
    std::nth_element(r.begin(), r.begin() + static_cast<long>(k), r.end());
    const float p = r[k];
    // The percentile finds the surface; the mean of returns near it removes the
    // percentile's outward bias (about +0.84 sigma at 80 %).
    double sum = 0.0;
    int cnt = 0;
    for (float v : r) {
      if (std::abs(v - p) <= o.static_band_m) {
        sum += v;
        ++cnt;
      }
    }
    if (cnt < o.min_stable_fraction * r.size()) continue;
    env.static_range_m[i] = static_cast<float>(sum / cnt);
  }
  env.open_range_m = first.range_max_m > 0 ? std::min<double>(first.range_max_m, o.max_range_m) : o.max_range_m;
  env.open_beam.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    env.open_beam[i] = std::isnan(env.static_range_m[i]) && nothing[i] >= o.min_return_fraction * env.scans_used;
  }
  completeStaticEnvironment(env, o);
  return env;
}

void completeStaticEnvironment(StaticEnvironment& env, const StaticEnvironmentOptions& o) {
  const std::size_t n = env.beams();
  env.points.clear();
  env.normals.clear();
  env.segments.clear();
  // Points, one per beam, then voxel-subsampled; segments between neighbours.
  std::vector<Eigen::Vector2d> beam_pt(n);
  std::vector<bool> has(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(env.static_range_m[i] <= o.max_range_m)) continue;  // NaN: no static surface
    const double a = env.angle_min_rad + static_cast<double>(i) * env.angle_increment_rad;
    beam_pt[i] = Eigen::Vector2d(std::cos(a), std::sin(a)) * env.static_range_m[i];
    has[i] = true;
  }
  std::unordered_set<int64_t> voxels;
  for (std::size_t i = 0; i < n; ++i) {
    if (!has[i]) continue;
    const int64_t vx = static_cast<int64_t>(std::floor(beam_pt[i].x() / o.point_spacing_m));
    const int64_t vy = static_cast<int64_t>(std::floor(beam_pt[i].y() / o.point_spacing_m));
    if (voxels.insert((vx << 32) ^ (vy & 0xffffffff)).second) env.points.push_back(beam_pt[i]);
    if (i + 1 < n && has[i + 1] && (beam_pt[i + 1] - beam_pt[i]).norm() <= o.max_segment_gap_m) {
      env.segments.emplace_back(beam_pt[i], beam_pt[i + 1]);
    }
  }
  // Normals by PCA over neighbours (points come in beam order, so a window
  // of neighbours in the list is searched; wrap-around is not needed).
  env.normals.resize(env.points.size(), Eigen::Vector2d(0, 0));
  for (std::size_t k = 0; k < env.points.size(); ++k) {
    // Far away the points thin out: widen the neighbourhood to the spacing.
    double gap = 1e9;
    if (k > 0) gap = std::min(gap, (env.points[k] - env.points[k - 1]).norm());
    if (k + 1 < env.points.size()) gap = std::min(gap, (env.points[k] - env.points[k + 1]).norm());
    const double rad = std::min(std::max(o.normal_radius_m, 2.5 * gap), 3.0 * o.max_segment_gap_m);
    const double r2 = rad * rad;
    Eigen::Vector2d mean(0, 0);
    int cnt = 0;
    const std::size_t lo = k > 40 ? k - 40 : 0, hi = std::min(env.points.size(), k + 41);
    for (std::size_t m = lo; m < hi; ++m) {
      if ((env.points[m] - env.points[k]).squaredNorm() <= r2) {
        mean += env.points[m];
        ++cnt;
      }
    }
    mean /= cnt;
    Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
    for (std::size_t m = lo; m < hi; ++m) {
      const Eigen::Vector2d d = env.points[m] - mean;
      if ((env.points[m] - env.points[k]).squaredNorm() <= r2) c += d * d.transpose();
    }
    // Smallest-eigenvalue eigenvector of the 2x2 scatter, in closed form.
    const double a = c(0, 0), b = c(0, 1), d = c(1, 1);
    const double lmin = 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    Eigen::Vector2d n = std::abs(b) > 1e-15 ? Eigen::Vector2d(b, lmin - a) : (a < d ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
    if (cnt < 3 || n.norm() < 1e-12) {
      env.normals[k] = Eigen::Vector2d(0, 0);  // no surface: claims no information
      continue;
    }
    n.normalize();
    if (n.dot(env.points[k]) > 0) n = -n;  // towards the sensor
    env.normals[k] = n;
  }
}

std::vector<MovingCluster> movingClusters(const sensors::Scan& scan, const StaticEnvironment& env,
                                          const MovingPointOptions& o) {
  std::vector<MovingCluster> out;
  if (scan.size() != env.beams()) return out;
  struct Raw {
    Eigen::Vector2d sum{0, 0};
    Eigen::Vector2d first{0, 0}, last{0, 0};
    int n = 0;
  };
  std::vector<Raw> raws;
  Raw cur;
  bool open = false;
  Eigen::Vector2d prev(0, 0);
  const double inc = std::abs(scan.angle_increment_rad);
  auto close = [&]() {
    if (open && cur.n >= o.min_cluster_points) {
      const double w = (cur.last - cur.first).norm();
      if (w >= o.min_cluster_width_m && w <= o.max_cluster_width_m) raws.push_back(cur);
    } else if (open && cur.n == 1 && o.single_return_spacing_m > 0 &&
               cur.first.norm() * inc >= o.single_return_spacing_m) {
      raws.push_back(cur);
    }
    open = false;
    cur = Raw();
  };
  for (std::size_t i = 0; i < scan.size(); ++i) {
    bool fg = false;
    if (scan.isReturn(i) && scan.ranges_m[i] <= o.max_range_m) {
      const float s = env.static_range_m[i];
      // A return on a beam that has no static surface is foreground too.
      fg = std::isnan(s) || scan.ranges_m[i] < s - o.foreground_margin_m;
    }
    if (!fg) {
      // A single missing beam does not split a leg.
      continue;
    }
    const Eigen::Vector2d p = scan.point(i);
    if (open && (p - prev).norm() > o.cluster_gap_m) close();
    if (!open) {
      open = true;
      cur.first = p;
    }
    cur.sum += p;
    cur.last = p;
    ++cur.n;
    prev = p;
  }
  close();

  // Merge leg clusters into people (greedy, nearest first).
  std::vector<Eigen::Vector2d> cents;
  std::vector<int> counts;
  std::vector<bool> full_leg;
  for (const auto& r : raws) {
    Eigen::Vector2d c = r.sum / r.n;
    if (o.arc_centre_correction && c.norm() > 1e-6) {
      // The outermost beams fall on average half a beam inside the body's
      // edges: add one beam spacing to the first-to-last width.
      const double spacing = c.norm() * std::abs(scan.angle_increment_rad);
      const double radius = 0.5 * ((r.last - r.first).norm() + spacing);
      c += c.normalized() * (0.25 * M_PI * radius);
    }
    cents.push_back(c);
    counts.push_back(r.n);
    full_leg.push_back(r.n >= o.min_cluster_points);
  }
  std::vector<bool> used(cents.size(), false);
  for (std::size_t i = 0; i < cents.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    Eigen::Vector2d c = cents[i];
    int members = 1, pts = counts[i], legs = full_leg[i] ? 1 : 0;
    for (std::size_t j = i + 1; j < cents.size(); ++j) {
      if (!used[j] && (cents[j] - cents[i]).norm() < o.merge_distance_m) {
        used[j] = true;
        c += cents[j];
        ++members;
        pts += counts[j];
        legs += full_leg[j] ? 1 : 0;
      }
    }
    c /= members;
    MovingCluster m;
    m.stamp_ns = scan.stamp_ns;
    m.position_m = c;
    m.npoints = pts;
    m.legs = legs;
    out.push_back(m);
  }
  return out;
}

}  // namespace laflector::calibration
