#include "sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/ground_truth_t.hpp>

#include "common/error.h"
#include "common/time.h"
#include "mapping/static_map.h"
#include "sensors/lcm_odometry_codec.h"
#include "sensors/lcm_scan_codec.h"
#include "sim/raycast.h"
#include "sim/rng.h"
#include "sim/trajectories.h"
#ifdef LAFLECTOR_SIM_HAVE_BAG
#include "sensors/ros1_bag_writer.h"
#endif

namespace laflector::sim {
namespace {

using Eigen::Vector2d;

int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

int64_t periodNs(double rate_hz) { return static_cast<int64_t>(std::llround(1e9 / rate_hz)); }

float noReturnValue(NoReturnStyle s) {
  switch (s) {
    case NoReturnStyle::kNaN: return std::numeric_limits<float>::quiet_NaN();
    case NoReturnStyle::kInf: return std::numeric_limits<float>::infinity();
    case NoReturnStyle::kZero: return 0.0f;
  }
  return 0.0f;
}

/// A sensor's precomputed view: beam directions in the site frame and the
/// static range of every beam.
struct SensorView {
  Vector2d origin;
  std::vector<Vector2d> dirs;
  std::vector<double> static_range;
};

StaticScene sceneFor(const World& world, const SensorSpec& s) {
  return StaticScene(world.staticSegments(s.mount_height_m), world.staticCircles(s.mount_height_m));
}

/// `s.pose` is T_site_sensor (for a sensor on a platform: at this scan).
SensorView makeView(const StaticScene& scene, const SensorSpec& s) {
  SensorView v;
  v.origin = s.pose.translation();
  const int n = s.beamCount();
  const float amin = s.angleMinRad(), inc = s.angleIncrementRad();
  v.dirs.resize(n);
  v.static_range.resize(n);
  for (int i = 0; i < n; ++i) {
    // Exactly the angle consumers compute from the scan's float fields.
    const double a = static_cast<double>(amin) + static_cast<double>(i) * static_cast<double>(inc) + s.pose.yaw;
    v.dirs[i] = {std::cos(a), std::sin(a)};
    v.static_range[i] = scene.cast(v.origin, v.dirs[i]);
  }
  return v;
}

/// Which body parts a plane at height h cuts: 0 none, 1 legs, 2 torso.
int partsAt(const BodySize& b, double h) {
  if (h < b.hip_height_m) return 1;
  if (h < b.shoulder_height_m) return 2;
  return 0;
}

bool faultActive(const SensorSpec& s, Fault::Kind k, double t, const Fault** which = nullptr) {
  for (const auto& f : s.faults) {
    if (f.kind == k && t >= f.t0_s && t < f.t1_s) {
      if (which) *which = &f;
      return true;
    }
  }
  return false;
}

/// Casts one scan; fills ranges (double, +inf = none) and the person index per beam (-1 = static/none).
void castScan(const Scenario& sc, const SensorSpec& s, const SensorView& v, const std::vector<BodyParts>& bodies,
              std::vector<double>& range, std::vector<int>& owner) {
  const int n = static_cast<int>(v.dirs.size());
  range = v.static_range;
  owner.assign(n, -1);
  const geometry::Pose2 T_sensor_site = s.pose.inverse();
  for (std::size_t p = 0; p < bodies.size(); ++p) {
    const BodyParts& b = bodies[p];
    if (!b.present || b.sitting) continue;
    const int parts = partsAt(sc.people[p].size, s.mount_height_m);
    if (parts == 0) continue;
    const double R = sc.people[p].boundingRadius();
    const Vector2d rel = T_sensor_site * b.center;
    const double d = rel.norm();
    if (d - R > s.range_max_m) continue;
    const double half = d > R ? std::asin(R / d) + 1e-6 : geometry::kPi;
    for (const auto& ir : beamsInSpan(s.angleMinRad(), s.angleIncrementRad(), n, std::atan2(rel.y(), rel.x()), half)) {
      for (int i = ir.first; i <= ir.last; ++i) {
        double t;
        if (parts == 1) {
          t = std::min(rayCircle(v.origin, v.dirs[i], b.legs[0]), rayCircle(v.origin, v.dirs[i], b.legs[1]));
        } else {
          t = rayEllipse(v.origin, v.dirs[i], b.torso);
        }
        if (t < range[i]) {
          range[i] = t;
          owner[i] = static_cast<int>(p);
        }
      }
    }
  }
}

std::vector<BodyParts> bodiesAt(const Scenario& sc, double t) {
  std::vector<BodyParts> out;
  out.reserve(sc.people.size());
  for (const auto& p : sc.people) out.push_back(p.at(t));
  return out;
}

sensors::Scan makeScanShell(const Scenario& sc, const SensorSpec& s, int64_t k, int64_t t_ns) {
  sensors::Scan scan;
  scan.sensor = s.name;
  scan.topic = s.topic.empty() ? "/" + s.name + "/scan" : s.topic;
  scan.stamp_ns = sc.epoch_ns + t_ns;
  scan.header_stamp_ns = scan.stamp_ns;
  scan.record_stamp_ns = scan.stamp_ns;
  scan.seq = k;
  scan.angle_min_rad = s.angleMinRad();
  scan.angle_increment_rad = s.angleIncrementRad();
  scan.scan_time_s = static_cast<float>(1.0 / s.rate_hz);
  scan.range_min_m = static_cast<float>(s.range_min_m);
  scan.range_max_m = static_cast<float>(s.range_max_m);
  return scan;
}

/// Noise, dropouts and the driver's no-return convention; returns the person
/// indices whose beams survived, with counts.
void finishRanges(const SensorSpec& s, const std::vector<double>& range, const std::vector<int>& owner, Rng& rng,
                  bool dropouts, std::vector<float>& out, std::vector<int>& hits_per_person) {
  const int n = static_cast<int>(range.size());
  out.resize(n);
  const float none = noReturnValue(s.no_return);
  for (int i = 0; i < n; ++i) {
    // Draw every beam's noise so that the stream does not depend on what was hit.
    const double noise = s.range_sigma_m > 0 ? rng.normal(0.0, s.range_sigma_m) : 0.0;
    const bool drop = dropouts && s.dropout_probability > 0 && rng.bernoulli(s.dropout_probability);
    const double r = range[i] + noise;
    if (!std::isfinite(range[i]) || drop || r > s.range_max_m || r < s.range_min_m) {
      out[i] = none;
      continue;
    }
    out[i] = static_cast<float>(r);
    if (owner[i] >= 0) ++hits_per_person[owner[i]];
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

}  // namespace

sensors::Scan simulateScan(const Scenario& sc, std::size_t si, double t_s, uint64_t noise_seed,
                           std::vector<int64_t>* hits) {
  SensorSpec s = sc.sensors.at(si);
  if (sc.platform.enabled) s.pose = sc.platform.poseAt(t_s) * s.pose;
  const SensorView v = makeView(sceneFor(sc.world, s), s);
  std::vector<double> range;
  std::vector<int> owner;
  castScan(sc, s, v, bodiesAt(sc, t_s), range, owner);
  sensors::Scan scan = makeScanShell(sc, s, 0, secondsToNs(t_s));
  Rng rng(noise_seed);
  std::vector<int> per(sc.people.size(), 0);
  finishRanges(s, range, owner, rng, false, scan.ranges_m, per);
  if (hits) {
    hits->clear();
    for (std::size_t p = 0; p < per.size(); ++p) if (per[p] > 0) hits->push_back(sc.people[p].id);
  }
  return scan;
}

SimOutput simulate(const Scenario& sc, const SimOptions& opt) {
  SimOutput out;
  out.scenario = sc;
  if (!opt.odometry) out.scenario.platform.odometry = false;
  if (opt.exact_odometry) {
    out.scenario.platform.noise = OdometryNoise{};
    out.scenario.platform.noise.d_sigma_m_per_sqrt_m = out.scenario.platform.noise.yaw_sigma_rad_per_sqrt_m = 0.0;
  }
  out.site = makeSite(out.scenario);
  const double duration = opt.duration_s > 0 ? opt.duration_s : sc.duration_s;
  const double lead = std::max(0.0, opt.lead_in_s);
  const int64_t duration_ns = secondsToNs(lead + duration);
  const int64_t gt_period = periodNs(sc.gt_rate_hz);
  const int64_t n_frames = (duration_ns + gt_period - 1) / gt_period;
  // hits[frame][person]: beams hitting the person in scans within +-half a frame.
  std::vector<std::vector<int>> frame_hits(static_cast<std::size_t>(n_frames), std::vector<int>(sc.people.size(), 0));

  struct Item {
    int64_t stamp;
    std::size_t sensor;
    sensors::Scan scan;
    std::vector<int64_t> hit_ids;
  };
  std::vector<Item> items;
  out.site_bumped = out.site;
  for (const auto& b : opt.bumps) {
    int found = 0;
    for (const auto& s : sc.sensors) found += s.name == b.sensor;
    if (found == 0) throw ConfigError("bump: scenario '" + sc.name + "' has no sensor '" + b.sensor + "'");
    for (const auto& b2 : opt.bumps)
      if (&b2 != &b && b2.sensor == b.sensor) throw ConfigError("bump: sensor '" + b.sensor + "' is bumped twice");
  }
  for (std::size_t si = 0; si < sc.sensors.size(); ++si) {
    const SensorSpec& s0 = sc.sensors[si];
    const StaticScene scene = sceneFor(sc.world, s0);
    const bool moving = sc.platform.enabled;
    const SensorView v0 = moving ? SensorView{} : makeView(scene, s0);
    // After a bump the sensor scans from its new pose.
    SensorSpec s1 = s0;
    double bump_t = std::numeric_limits<double>::infinity();
    for (const auto& b : opt.bumps) {
      if (b.sensor != s0.name) continue;
      bump_t = b.t_s;
      s1.pose = s0.pose * b.delta;
      out.site_bumped.sensors[si].pose = s1.pose;
    }
    const SensorView v1 = std::isfinite(bump_t) && !moving ? makeView(scene, s1) : v0;
    SensorSpec s_now;  // a sensor on the platform: its site pose at this scan
    SensorView v_now;
    const int64_t period = periodNs(s0.rate_hz);
    const int64_t phase = secondsToNs(s0.phase_s);
    std::vector<double> range;
    std::vector<int> owner;
    for (int64_t k = 0; phase + k * period < duration_ns; ++k) {
      const int64_t t_ns = phase + k * period;
      const double t = nsToSeconds(t_ns) - lead;  // scenario time
      const bool bumped = t >= bump_t;
      const SensorSpec* sp = bumped ? &s1 : &s0;
      const SensorView* vp = bumped ? &v1 : &v0;
      if (moving) {
        s_now = *sp;
        s_now.pose = sc.platform.poseAt(t) * sp->pose;
        v_now = makeView(scene, s_now);
        sp = &s_now;
        vp = &v_now;
      }
      const SensorSpec& s = *sp;
      const SensorView& v = *vp;
      if (faultActive(s, Fault::Kind::kStop, t)) continue;
      castScan(sc, s, v, bodiesAt(sc, t), range, owner);
      Rng rng(mixSeed(mixSeed(sc.rng_seed, 1000 + si), static_cast<uint64_t>(k)));
      Item it{0, si, makeScanShell(sc, s, k, t_ns), {}};
      std::vector<int> per(sc.people.size(), 0);
      finishRanges(s, range, owner, rng, true, it.scan.ranges_m, per);
      const Fault* f = nullptr;
      if (faultActive(s, Fault::Kind::kTruncate, t, &f) && rng.bernoulli(f->probability)) {
        const std::size_t keep = static_cast<std::size_t>(std::lround(rng.uniform(0.3, 0.9) * it.scan.ranges_m.size()));
        // Hits on the cut-off beams are gone too.
        for (std::size_t i = keep; i < it.scan.ranges_m.size(); ++i) {
          if (owner[i] >= 0 && sensors::classifyBeam(it.scan.ranges_m[i], it.scan.range_min_m, it.scan.range_max_m) ==
                                   sensors::BeamClass::kReturn) {
            --per[owner[i]];
          }
        }
        it.scan.ranges_m.resize(std::max<std::size_t>(keep, 1));
      }
      if (faultActive(s, Fault::Kind::kJitter, t, &f)) {
        const int64_t j = secondsToNs(rng.normal(0.0, f->jitter_sigma_s));
        it.scan.stamp_ns += j;
        it.scan.header_stamp_ns += j;  // the driver's stamp is off; record time stays true
      }
      it.stamp = it.scan.stamp_ns;
      // A scan counts for every frame it is this sensor's nearest scan to:
      // frames f with t - period/2 < f * gt_period <= t + period/2.
      const int64_t f_lo = std::max<int64_t>(0, floorDiv(t_ns - period / 2, gt_period) + 1);
      const int64_t f_hi = std::min<int64_t>(n_frames - 1, floorDiv(t_ns + period / 2, gt_period));
      for (std::size_t p = 0; p < per.size(); ++p) {
        if (per[p] <= 0) continue;
        it.hit_ids.push_back(sc.people[p].id);
        for (int64_t f = f_lo; f <= f_hi; ++f) frame_hits[static_cast<std::size_t>(f)][p] += per[p];
      }
      items.push_back(std::move(it));
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.stamp != b.stamp ? a.stamp < b.stamp : a.sensor < b.sensor;
  });
  out.scans.reserve(items.size());
  out.scan_hits.reserve(items.size());
  for (auto& it : items) {
    out.scans.push_back(std::move(it.scan));
    out.scan_hits.push_back(std::move(it.hit_ids));
  }

  // Ground truth, persons in id order.
  std::vector<std::size_t> order(sc.people.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sc.people[a].id < sc.people[b].id; });
  for (int64_t f = 0; f < n_frames; ++f) {
    const double t = nsToSeconds(f * gt_period) - lead;
    for (std::size_t p : order) {
      const BodyParts b = sc.people[p].at(t);
      if (!b.present) continue;
      GroundTruthRow row;
      row.stamp_ns = sc.epoch_ns + f * gt_period;
      row.person_id = sc.people[p].id;
      row.x = b.center.x();
      row.y = b.center.y();
      row.vx = b.velocity.x();
      row.vy = b.velocity.y();
      row.group = sc.people[p].group;
      row.sitting = b.sitting;
      row.hits = frame_hits[static_cast<std::size_t>(f)][p];
      out.ground_truth.push_back(row);
    }
  }
  if (sc.platform.enabled) {
    for (int64_t f = 0; f < n_frames; ++f) {
      const double t = nsToSeconds(f * gt_period) - lead;
      out.platform_truth.push_back({sc.epoch_ns + f * gt_period, sc.platform.poseAt(t)});
    }
    if (out.scenario.platform.odometry) {
      out.odometry = simulateOdometry(out.scenario.platform, -lead, nsToSeconds(duration_ns) - lead,
                                      sc.epoch_ns + secondsToNs(lead), mixSeed(sc.rng_seed, 0x0D0));
    }
  }
  return out;
}

SensorBump parseSensorBump(const std::string& text) {
  std::vector<std::string> f;
  std::istringstream in(text + ",");
  for (std::string field; std::getline(in, field, ',');) f.push_back(field);
  const std::string usage = "--bump '" + text + "': expected SENSOR,T_S,DX_M,DY_M,DYAW_DEG";
  if (f.size() != 5 || f[0].empty()) throw ConfigError(usage);
  double v[4];
  for (int i = 0; i < 4; ++i) {
    std::size_t used = 0;
    try {
      v[i] = std::stod(f[static_cast<std::size_t>(i) + 1], &used);
    } catch (const std::exception&) {
      throw ConfigError(usage);
    }
    if (used != f[static_cast<std::size_t>(i) + 1].size() || !std::isfinite(v[i])) throw ConfigError(usage);
  }
  if (v[0] < 0) throw ConfigError(usage + " (T_S >= 0)");
  return {f[0], v[0], geometry::Pose2(v[1], v[2], geometry::degToRad(v[3]))};
}

site::Site makeSite(const Scenario& sc) {
  site::Site site;
  site.name = sc.world.name;
  if (sc.platform.enabled) {
    site.map = "map.yaml";  // writeOutputs() writes the world's map there
    // The sensors' poses are their mounts; the odometry frame starts where
    // the platform stands before it drives.
    site::PlatformConfig pc;
    pc.odometry = sc.platform.odometry ? sensors::kOdometryChannel : "";
    pc.odom_frame = sc.platform.odom_frame;
    pc.base_frame = sc.platform.base_frame;
    pc.initial_pose = sc.platform.poseAt(0.0);
    // The site's map is the world's: the platform localizes in it, on its
    // odometry (or on scan matching without).
    pc.ego_motion = site::EgoMotion::kMap;
    site.platform = pc;
  }
  for (const auto& s : sc.sensors) {
    site::SensorConfig c;
    c.name = s.name;
    c.topic = s.topic.empty() ? "/" + s.name + "/scan" : s.topic;
    c.channel = "SCAN_" + s.name;
    c.pose = s.pose;
    c.mount = s.isTorso() ? site::MountHeight::kTorso : site::MountHeight::kLeg;
    c.mount_height_m = s.mount_height_m;
    site.sensors.push_back(c);
  }
  bool has_room = false;
  for (const auto& z : sc.world.zones) {
    site.zones.push_back({z.name, z.polygon});
    has_room = has_room || z.name == "room";
  }
  if (!has_room) {
    const Vector2d lo = sc.world.boundsMin(), hi = sc.world.boundsMax();
    // The room is the largest wall polyline's box; corridors outside doors are excluded.
    Vector2d rlo = lo, rhi = hi;
    double best = -1;
    for (const auto& w : sc.world.walls) {
      Vector2d a = w.front(), b = w.front();
      for (const auto& p : w) {
        a = a.cwiseMin(p);
        b = b.cwiseMax(p);
      }
      const double area = (b - a).prod();
      if (area > best) {
        best = area;
        rlo = a;
        rhi = b;
      }
    }
    // Halls made of two polylines: join the boxes of every polyline with area.
    for (const auto& w : sc.world.walls) {
      Vector2d a = w.front(), b = w.front();
      for (const auto& p : w) {
        a = a.cwiseMin(p);
        b = b.cwiseMax(p);
      }
      if ((b - a).prod() > 0.25 * best) {
        rlo = rlo.cwiseMin(a);
        rhi = rhi.cwiseMax(b);
      }
    }
    site.zones.push_back({"room", {{rlo.x(), rlo.y()}, {rhi.x(), rlo.y()}, {rhi.x(), rhi.y()}, {rlo.x(), rhi.y()}}});
  }
  for (const auto& d : sc.world.doors) site.lines.push_back({d.name, d.a, d.b});
  return site;
}

std::string groundTruthCsv(const std::vector<GroundTruthRow>& rows) {
  bool groups = false;
  for (const auto& r : rows) groups = groups || r.group != 0;
  std::string s = groups ? "t,person_id,x,y,vx,vy,sitting,visible,hits,group\n" : "t,person_id,x,y,vx,vy,sitting,visible,hits\n";
  char buf[256];
  for (const auto& r : rows) {
    // Microseconds, rounded, printed exactly (a double would print noise digits at 1.7e9 s).
    const long long us = static_cast<long long>((r.stamp_ns + 500) / 1000);
    std::snprintf(buf, sizeof(buf), "%lld.%06lld,%lld,%.6f,%.6f,%.4f,%.4f,%d,%d,%d\n", us / 1000000, us % 1000000,
                  static_cast<long long>(r.person_id), r.x,
                  r.y, r.vx, r.vy, r.sitting ? 1 : 0, r.visible() ? 1 : 0, r.hits);
    s += buf;
    if (groups) {
      s.back() = ',';
      s += std::to_string(r.group) + "\n";
    }
  }
  return s;
}

namespace {

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write");
  f << text;
  if (!f) throw Error(path + ": write failed");
}

/// "SEC.USEC" of a stamp, rounded to the microsecond, printed exactly.
std::string stampText(int64_t stamp_ns) {
  const long long us = static_cast<long long>((stamp_ns + 500) / 1000);
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%lld.%06lld", us / 1000000, us % 1000000);
  return buf;
}

}  // namespace

std::string platformTruthCsv(const std::vector<PlatformTruthRow>& rows) {
  std::string s = "t,x,y,yaw_rad\n";
  char buf[128];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f\n", r.pose.x, r.pose.y, r.pose.yaw);
    s += stampText(r.stamp_ns) + buf;
  }
  return s;
}

std::string odometryCsv(const std::vector<sensors::OdometrySample>& rows) {
  std::string s = "t,x,y,yaw_rad,v_mps,w_radps\n";
  char buf[160];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f,%.5f,%.5f\n", r.T_odom_base.x, r.T_odom_base.y, r.T_odom_base.yaw,
                  r.vx_mps, r.wz_radps);
    s += stampText(r.stamp_ns) + buf;
  }
  return s;
}

mapping::StaticMap worldMap(const Scenario& sc, double resolution_m) {
  double h = std::numeric_limits<double>::infinity();
  for (const auto& s : sc.sensors) h = std::min(h, s.mount_height_m);
  if (!std::isfinite(h)) h = 0.25;
  mapping::StaticMapOptions mo;
  mo.resolution_m = resolution_m;
  const Vector2d lo = sc.world.boundsMin(), hi = sc.world.boundsMax();
  mapping::StaticMap map = mapping::StaticMap::blank(lo.x() - 0.5, hi.x() + 0.5, lo.y() - 0.5, hi.y() + 0.5, mo);
  int cx = 0, cy = 0;
  for (int y = 0; y < map.sizeY(); ++y) {
    for (int x = 0; x < map.sizeX(); ++x) {
      const Vector2d p(map.xMin() + (x + 0.5) * resolution_m, map.yMin() + (y + 0.5) * resolution_m);
      if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y()) map.setCell(x, y, mapping::CellState::kFree);
    }
  }
  auto mark = [&](const Vector2d& p) {
    if (map.cellOf(p, cx, cy)) map.setCell(cx, cy, mapping::CellState::kOccupied);
  };
  const double step = 0.25 * resolution_m;
  for (const auto& seg : sc.world.staticSegments(h)) {
    const double len = (seg.b - seg.a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 0; i <= n; ++i) mark(seg.a + (seg.b - seg.a) * (static_cast<double>(i) / n));
  }
  for (const auto& c : sc.world.staticCircles(h)) {
    for (double r = 0.0; r <= c.radius_m + 1e-9; r += step) {
      const int n = std::max(1, static_cast<int>(std::ceil(2.0 * geometry::kPi * r / step)));
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * geometry::kPi * i / n;
        mark(c.center + r * Vector2d(std::cos(a), std::sin(a)));
      }
    }
  }
  return map;
}

void writeScanLog(const SimOutput& out, const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  lcm::LogFile log(path, "w");
  if (!log.good()) throw Error(path + ": cannot write the LCM log");
  int64_t eventnum = 0;
  std::vector<uint8_t> buf;
  auto write = [&](int64_t utime, const std::string& channel, const auto& msg) {
    const int size = msg.getEncodedSize();
    buf.resize(static_cast<std::size_t>(size));
    msg.encode(buf.data(), 0, size);
    lcm::LogEvent ev;
    ev.eventnum = eventnum++;
    ev.timestamp = utime;
    ev.channel = channel;
    ev.datalen = size;
    ev.data = buf.data();
    if (log.writeEvent(&ev) != 0) throw Error(path + ": write failed");
  };
  std::size_t gi = 0;
  const auto& gt = out.ground_truth;
  auto flushGt = [&](int64_t until_ns, bool all) {
    while (gi < gt.size() && (all || gt[gi].stamp_ns <= until_ns)) {
      const int64_t stamp = gt[gi].stamp_ns;
      laflector_lcm::ground_truth_t m{};
      m.utime = nsToUtime(stamp);
      for (; gi < gt.size() && gt[gi].stamp_ns == stamp; ++gi) {
        m.person_id.push_back(gt[gi].person_id);
        m.x.push_back(gt[gi].x);
        m.y.push_back(gt[gi].y);
        m.visible_plane.push_back(gt[gi].sitting ? 0 : 1);
      }
      m.npeople = static_cast<int32_t>(m.person_id.size());
      write(m.utime, "GROUND_TRUTH", m);
    }
  };
  // Odometry on ODOMETRY, before the scans of its stamp (an odometry
  // driver publishes as it measures).
  std::size_t oi = 0;
  auto flushOdometry = [&](int64_t until_ns) {
    for (; oi < out.odometry.size() && out.odometry[oi].stamp_ns <= until_ns; ++oi)
      write(nsToUtime(out.odometry[oi].stamp_ns), sensors::kOdometryChannel, sensors::toLcm(out.odometry[oi]));
  };
  for (const auto& scan : out.scans) {
    flushGt(scan.stamp_ns - 1, false);
    flushOdometry(scan.stamp_ns);
    const auto* cfg = out.site.findByName(scan.sensor);
    write(nsToUtime(scan.stamp_ns), cfg ? cfg->channel : "SCAN_" + scan.sensor, sensors::toLcm(scan));
  }
  flushGt(0, true);
  flushOdometry(std::numeric_limits<int64_t>::max());
}

void writeOutputs(const SimOutput& out, const std::string& dir, const SimOptions& opt) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder: " + ec.message());
  const Scenario& sc = out.scenario;

  if (opt.write_lcmlog) writeScanLog(out, dir + "/scans.lcmlog");

#ifdef LAFLECTOR_SIM_HAVE_BAG
  if (opt.write_bag) {
    sensors::Ros1BagWriter bag(dir + "/scans.bag");
    const PlatformSpec& pf = sc.platform;
    if (pf.enabled && !out.scans.empty()) {
      // The mounts, once before the first scan.
      std::vector<sensors::FrameTransform> mounts;
      for (const auto& s : sc.sensors) mounts.push_back({out.scans.front().stamp_ns, pf.base_frame, s.name, s.pose});
      bag.writeTf("/tf_static", mounts, out.scans.front().stamp_ns);
    }
    std::size_t oi = 0;
    auto flushOdometry = [&](int64_t until_ns) {
      for (; oi < out.odometry.size() && out.odometry[oi].stamp_ns <= until_ns; ++oi) {
        const sensors::OdometrySample& o = out.odometry[oi];
        bag.writeOdometry(pf.odometry_topic, o);
        bag.writeTf("/tf", {{o.stamp_ns, pf.odom_frame, pf.base_frame, o.T_odom_base}}, o.stamp_ns);
      }
    };
    for (const auto& scan : out.scans) {
      flushOdometry(scan.record_stamp_ns != 0 ? scan.record_stamp_ns : scan.stamp_ns);
      const auto* cfg = out.site.findByName(scan.sensor);
      bag.write(cfg ? cfg->topic : scan.topic, scan, scan.sensor);
    }
    flushOdometry(std::numeric_limits<int64_t>::max());
    bag.close();
  }
#endif
  if (sc.platform.enabled) {
    writeText(dir + "/gt_platform.csv", platformTruthCsv(out.platform_truth));
    writeText(dir + "/odometry.csv", odometryCsv(out.odometry));
    worldMap(sc).saveRosMap(dir + "/map.yaml", "map.png");
  }

  writeText(dir + "/gt_tracks.csv", groundTruthCsv(out.ground_truth));
  site::saveSite(out.site, dir + "/site.yaml");
  if (out.site.platform && !out.site.platform->odometry.empty()) {
    // scans.bag carries the odometry on /odom, scans.lcmlog on ODOMETRY.
    site::Site bag_site = out.site;
    bag_site.platform->odometry = sc.platform.odometry_topic;
    site::saveSite(bag_site, dir + "/site_bag.yaml");
  }
  if (!opt.bumps.empty()) site::saveSite(out.site_bumped, dir + "/site_bumped.yaml");
  saveWorld(sc.world, dir + "/world.yaml");
}

SimOutput simulateEmpty(const Scenario& scenario, double seconds) {
  Scenario sc = scenario;
  sc.people.clear();
  for (auto& s : sc.sensors) s.faults.clear();
  sc.epoch_ns -= secondsToNs(seconds);
  sc.rng_seed = mixSeed(sc.rng_seed, 0xE3B7);  // other range noise than the scene's first seconds
  SimOptions opt;
  opt.duration_s = seconds;
  return simulate(sc, opt);
}

namespace {

void writeEmpty(const Scenario& sc, const SimOptions& opt, const std::string& out_dir) {
  const std::string path = out_dir + "/empty_scans.lcmlog";
  if (opt.empty_s > 0 && opt.write_lcmlog) writeScanLog(simulateEmpty(sc, opt.empty_s), path);
}

}  // namespace

std::string runSimulator(const std::string& name, int run, uint64_t seed, const std::string& out_dir,
                         double duration_s, double lead_in_s, const std::vector<SensorBump>& bumps, bool odometry,
                         bool exact_odometry) {
  if (duration_s < 0 || lead_in_s < 0) throw ConfigError("--duration and --lead-in must be >= 0");
  const Scenario sc = makeScenario(name, run, seed);
  if ((!odometry || exact_odometry) && !sc.platform.enabled) {
    throw ConfigError(std::string(odometry ? "--exact-odometry" : "--no-odometry") + ": scenario '" + name +
                      "' has no platform (robot, robot_empty have one)");
  }
  if (!odometry && exact_odometry) throw ConfigError("--no-odometry and --exact-odometry exclude each other");
  SimOptions opt;
  opt.odometry = odometry;
  opt.exact_odometry = exact_odometry;
  opt.duration_s = duration_s;
  opt.lead_in_s = lead_in_s;
  opt.bumps = bumps;
  const SimOutput out = simulate(sc, opt);
  writeOutputs(out, out_dir, opt);
  writeEmpty(sc, opt, out_dir);
  std::map<int64_t, int> ids;
  for (const auto& r : out.ground_truth) ids[r.person_id]++;
  std::ostringstream o;
  o << "laflector-sim: " << name << " run " << run << " seed " << seed << ": " << sc.sensors.size() << " sensors, "
    << out.scans.size() << " scans, " << ids.size() << " people, "
    << fmt("%.1f", lead_in_s + (opt.duration_s > 0 ? opt.duration_s : sc.duration_s)) << " s";
  if (sc.platform.enabled) {
    o << ", platform drives " << fmt("%.1f", sc.platform.states.back().s_m - sc.platform.states.front().s_m) << " m, "
      << (out.odometry.empty() ? std::string("no odometry") : std::to_string(out.odometry.size()) + " odometry messages");
  }
  o << " -> " << out_dir;
  return o.str();
}

std::string runTrajectories(const std::string& file, const std::string& window, int sensors, uint64_t seed,
                            const std::string& out_dir, double lead_in_s, const std::vector<SensorBump>& bumps) {
  if (lead_in_s < 0) throw ConfigError("--lead-in must be >= 0");
  const TrajectorySet set = readTrajectories(file);
  TrajectorySceneOptions to;
  to.sensors = sensors;
  to.seed = seed;
  if (!window.empty()) {
    const TimeWindow w = parseWindow(window);
    to.has_window = true;
    to.window_start_s = w.start_s;
    to.window_duration_s = w.duration_s;
  }
  TimeWindow chosen;
  const Scenario sc = makeTrajectoryScenario(set, to, &chosen);
  SimOptions opt;
  opt.lead_in_s = lead_in_s;
  opt.bumps = bumps;
  const SimOutput out = simulate(sc, opt);
  writeOutputs(out, out_dir, opt);
  writeEmpty(sc, opt, out_dir);
  std::ostringstream o;
  o << "laflector-sim: trajectories " << file << " (" << set.format;
  if (set.frame_step > 0) o << ", frame step " << set.frame_step;
  o << (set.groups > 0 ? ", " + std::to_string(set.groups) + " groups" : "") << "): window "
    << fmt("%.3f", chosen.start_s) << "," << fmt("%.3f", chosen.duration_s) << " s ("
    << (to.has_window ? "given" : "densest") << ", " << fmt("%.2f", chosen.mean_people) << " people at once on average), "
    << sc.people.size() << " people, " << sc.sensors.size() << " sensors, " << out.scans.size() << " scans, "
    << out.ground_truth.size() << " GT rows";
  if (set.skips.total() > 0) o << ", skipped " << set.skips.summary();
  o << " -> " << out_dir;
  return o.str();
}

}  // namespace laflector::sim
