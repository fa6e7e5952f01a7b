#include "hard_layouts.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

#include "calibration/correlative_search.h"
#include "calibration/landscape.h"
#include "sim/raycast.h"
#include "sim/rng.h"
#include "sim/simulate.h"
#include "sim/world.h"
#include "sim_calibration.h"

namespace laflector::calibration::hard {
namespace {

using geometry::Pose2;
using simtest::freePoint;

sim::Obstacle pillar(const Eigen::Vector2d& c, double r) {
  sim::Obstacle o;
  o.kind = sim::Obstacle::Kind::kCircle;
  o.name = "pillar";
  o.center = c;
  o.radius_m = r;
  o.height_m = 3.0;
  return o;
}

sim::Obstacle box(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw) {
  sim::Obstacle o;
  o.kind = sim::Obstacle::Kind::kBox;
  o.name = "box";
  o.center = c;
  o.size_m = size;
  o.yaw_rad = yaw;
  o.height_m = 1.5;
  return o;
}

// A closed rectangle. The door is only a counting line for the site file
// (no gap in the wall, which would break the symmetry these layouts need).
void rectangle(sim::World& w, double width, double depth) {
  w.walls.push_back({{0, 0}, {width, 0}, {width, depth}, {0, depth}, {0, 0}});
  w.doors.push_back({"door", {0, 0.5 * depth + 0.45}, {0, 0.5 * depth - 0.45}});
  w.zones.push_back({"room", {{0, 0}, {width, 0}, {width, depth}, {0, depth}}});
}

sim::SensorSpec sensor(const std::string& name, const Eigen::Vector2d& p, double yaw, double range_m,
                       double fov_deg, sim::Rng& r) {
  sim::SensorSpec s;
  s.name = name;
  s.topic = "/" + name + "/scan";
  s.pose = Pose2(p.x(), p.y(), yaw);
  s.fov_deg = fov_deg;
  s.resolution_deg = r.bernoulli(0.5) ? 0.5 : 0.25;
  s.rate_hz = r.bernoulli(0.5) ? 10.0 : 15.0;
  s.phase_s = r.uniform(0.0, 1.0 / s.rate_hz);
  s.range_max_m = range_m;
  s.range_sigma_m = 0.01;
  s.mount_height_m = r.uniform(0.2, 0.3);
  return s;
}

// Whether sensor s sees floor point p well enough to resolve a person's
// legs there (two returns on a 12 cm leg), `inside_deg` inside its field of
// view, within `range_share` of that range and with nothing static in the
// way.
bool seesFloor(const sim::SensorSpec& s, const sim::StaticScene& scene, const Eigen::Vector2d& p,
               double inside_deg = 1.0, double range_share = 1.0) {
  const Eigen::Vector2d d = p - s.pose.translation();
  const double r = d.norm();
  const double legible_m = 0.06 / geometry::degToRad(s.resolution_deg);
  if (r < 0.5 || r > range_share * std::min(s.range_max_m - 0.5, legible_m)) return false;
  const double bearing = geometry::wrapAngle(std::atan2(d.y(), d.x()) - s.pose.yaw);
  if (s.fov_deg < 359.0 && std::abs(bearing) > geometry::degToRad(0.5 * s.fov_deg - inside_deg)) return false;
  return scene.cast(s.pose.translation(), d / r) > r + 0.2;
}

// Where people may walk: inside the walls with 0.5 m to spare.
// Walks::kBetween: person k walks between sensors k and k+1 and, on every
// leg of the walk, through floor both of them see (when there is any): what
// the report asks the user to record, so that both sensors see the same
// person at the same time. A straight walk from one sensor to the next may
// never be seen by both (each one's blind sector facing the other, or the
// way between them in one's blind sector while both see the floor beside it).
void addPeople(sim::Scenario& sc, sim::Rng& r, Walks walks, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const int n_sensors = static_cast<int>(sc.sensors.size());
  std::vector<sim::StaticScene> scenes;
  if (walks == Walks::kBetween) {
    for (const auto& s : sc.sensors) {
      scenes.emplace_back(sc.world.staticSegments(s.mount_height_m), sc.world.staticCircles(s.mount_height_m));
    }
  }
  // Walkable floor both sensors a and b see, with margin (0.25 m grid).
  auto coVisible = [&](int a, int b) {
    std::vector<Eigen::Vector2d> out;
    for (double x = lo.x(); x <= hi.x(); x += 0.25) {
      for (double y = lo.y(); y <= hi.y(); y += 0.25) {
        const Eigen::Vector2d p(x, y);
        if (sc.world.clearance(p) < 0.5) continue;
        if (seesFloor(sc.sensors[static_cast<std::size_t>(a)], scenes[static_cast<std::size_t>(a)], p, 5.0, 0.8) &&
            seesFloor(sc.sensors[static_cast<std::size_t>(b)], scenes[static_cast<std::size_t>(b)], p, 5.0, 0.8))
          out.push_back(p);
      }
    }
    return out;
  };
  for (int id = 1; id <= 3; ++id) {
    sim::Person person;
    person.id = id;
    person.gait_phase0_rad = r.uniform(0.0, 2.0 * M_PI);
    // Near sensor k, 0.6-1.5 m in front of it, kept inside the walls.
    auto nearSensor = [&](int k) {
      const Pose2& T = sc.sensors[static_cast<std::size_t>(k)].pose;
      for (int tries = 0; tries < 200; ++tries) {
        const double a = T.yaw + r.uniform(-1.2, 1.2), d = r.uniform(0.6, 1.5);
        Eigen::Vector2d p(T.x + d * std::cos(a), T.y + d * std::sin(a));
        p = p.cwiseMax(lo).cwiseMin(hi);
        if (sc.world.clearance(p) >= 0.5) return p;
      }
      return freePoint(r, sc.world, lo, hi, 0.5);
    };
    Eigen::Vector2d start;
    int a = (id - 1) % n_sensors, b = id % n_sensors;
    std::vector<Eigen::Vector2d> both;
    if (walks == Walks::kBetween) {
      both = coVisible(a, b);
      start = nearSensor(a);
    } else {
      start = freePoint(r, sc.world, lo, hi, 0.5);
    }
    // A stretch through the floor both see: from one point of it to another
    // at least 2 m away where there is one (the farthest of a few draws).
    auto throughBoth = [&](sim::PathBuilder& pb) {
      const Eigen::Vector2d p = both[r.uniformInt(both.size())];
      Eigen::Vector2d q = p;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector2d c = both[r.uniformInt(both.size())];
        if ((c - p).norm() > (q - p).norm()) q = c;
        if ((q - p).norm() >= 2.0) break;
      }
      pb.walkTo(p, r.uniform(0.9, 1.4));
      if ((q - p).norm() > 0.3) pb.walkTo(q, r.uniform(0.9, 1.4));
    };
    sim::PathBuilder pb(start, r.uniform(0.0, 2.0));
    bool to_b = true;
    while (pb.time() < sc.duration_s) {
      Eigen::Vector2d next;
      if (walks == Walks::kBetween) {
        if (!both.empty()) throughBoth(pb);
        next = nearSensor(to_b ? b : a);
        to_b = !to_b;
      } else {
        next = freePoint(r, sc.world, lo, hi, 0.5);
        if ((next - pb.position()).norm() < 2.0) continue;
      }
      pb.walkTo(next, r.uniform(0.9, 1.4));
    }
    person.phases = pb.build();
    sc.people.push_back(person);
  }
}

}  // namespace

const std::vector<std::string>& layoutNames() {
  static const std::vector<std::string> names{"corridor_22", "corridor_16", "hall_24",
                                              "hall_18",     "mirror_room", "little_shared"};
  return names;
}

sim::Scenario makeHardLayout(const std::string& name, int run, Walks walks) {
  sim::Scenario sc;
  sc.name = name;
  sc.run = run;
  uint64_t layout_seed = 0;
  for (char c : name) layout_seed = layout_seed * 131 + static_cast<unsigned char>(c);
  sc.seed = sim::mixSeed(layout_seed, static_cast<uint64_t>(run));
  sc.rng_seed = sim::mixSeed(sc.seed, walks == Walks::kBetween ? 2 : 1);
  sc.duration_s = 40.0;
  sc.gt_rate_hz = 10.0;
  sim::Rng r(sc.seed);
  sim::World& w = sc.world;
  w.name = name;
  auto yaw = [&] { return r.uniform(-M_PI, M_PI); };
  Eigen::Vector2d lo, hi;
  if (name == "corridor_22" || name == "corridor_16") {
    // Plain walls, closed ends: the same from both ends. corridor_22's
    // sensors see one end each (20 m range); corridor_16's (10 m) see no
    // far end: the walls slide along the axis.
    const bool l = name == "corridor_22";
    const double len = l ? 22.0 : 16.0, wid = l ? 2.2 : 3.0, range = l ? 20.0 : 10.0;
    rectangle(w, len, wid);
    const double xs[3] = {r.uniform(1.2, 2.2), 0.5 * len + r.uniform(-1.0, 1.0), len - r.uniform(1.2, 2.2)};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p(xs[k], r.uniform(0.4, wid - 0.4));
      sc.sensors.push_back(sensor("lidar_" + std::string(1, static_cast<char>('a' + k)), p, yaw(), range, 270.0, r));
    }
    lo = {0.5, 0.5};
    hi = {len - 0.5, wid - 0.5};
  } else if (name == "hall_24" || name == "hall_18") {
    const bool big = name == "hall_24";
    const double W = big ? 24.0 : 18.0, D = big ? 18.0 : 14.0;
    rectangle(w, W, D);
    const int pillars = big ? 3 : 4;
    for (int k = 0; k < pillars; ++k) {
      w.obstacles.push_back(pillar({r.uniform(3.0, W - 3.0), r.uniform(3.0, D - 3.0)}, r.uniform(0.2, 0.35)));
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = freePoint(r, w, {2.0, 2.0}, {W - 2.0, D - 2.0}, 0.8);
      sc.sensors.push_back(sensor("lidar_" + std::string(1, static_cast<char>('a' + k)), p, yaw(), 20.0,
                                  r.bernoulli(0.5) ? 360.0 : 270.0, r));
    }
    lo = {1.0, 1.0};
    hi = {W - 1.0, D - 1.0};
  } else if (name == "mirror_room") {
    // A 12 x 8 m room whose furniture repeats under a half turn about the
    // centre: every pose has an exact twin.
    const double W = 12.0, D = 8.0;
    rectangle(w, W, D);
    const Eigen::Vector2d c(0.5 * W, 0.5 * D);
    const Eigen::Vector2d p1(3.0, 2.2), b1(3.5, 5.6);
    w.obstacles.push_back(pillar(p1, 0.25));
    w.obstacles.push_back(pillar(2 * c - p1, 0.25));
    w.obstacles.push_back(box(b1, {1.6, 0.6}, 0.0));
    w.obstacles.push_back(box(2 * c - b1, {1.6, 0.6}, 0.0));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = freePoint(r, w, {0.6, 0.6}, {W - 0.6, D - 0.6}, 0.6);
      sc.sensors.push_back(sensor("lidar_" + std::string(1, static_cast<char>('a' + k)), p, yaw(), 15.0, 270.0, r));
    }
    lo = {0.6, 0.6};
    hi = {W - 0.6, D - 0.6};
  } else if (name == "little_shared") {
    // A 20 x 16 m hall; three short-range sensors on three walls, looking
    // in: each sees its own wall and a pillar or two, the floor between
    // them is what they share.
    const double W = 20.0, D = 16.0;
    rectangle(w, W, D);
    for (int k = 0; k < 3; ++k) {
      w.obstacles.push_back(pillar({r.uniform(4.0, W - 4.0), r.uniform(4.0, D - 4.0)}, r.uniform(0.2, 0.3)));
    }
    const Eigen::Vector2d ps[3] = {{0.4, r.uniform(5.0, 11.0)}, {r.uniform(7.0, 13.0), 0.4}, {W - 0.4, r.uniform(5.0, 11.0)}};
    const double yaws[3] = {0.0, 0.5 * M_PI, M_PI};
    for (int k = 0; k < 3; ++k) {
      sc.sensors.push_back(sensor("lidar_" + std::string(1, static_cast<char>('a' + k)), ps[k],
                                  yaws[k] + r.uniform(-0.3, 0.3), 12.0, 180.0, r));
    }
    lo = {1.0, 1.0};
    hi = {W - 1.0, D - 1.0};
  } else {
    throw std::invalid_argument("unknown hard layout '" + name + "'");
  }
  addPeople(sc, r, walks, lo, hi);
  return sc;
}

LayoutOutcome runHardLayout(const std::string& name, int run, Walks walks, const CalibrationOptions& options) {
  const std::clock_t c0 = std::clock();
  LayoutOutcome out;
  out.layout = name;
  out.run = run;
  out.walks = walks;
  const sim::Scenario sc = makeHardLayout(name, run, walks);
  const sim::SimOutput sim_out = sim::simulate(sc);
  simtest::SimRecordings sr = simtest::recordingsOf(sc, sim_out);
  const std::vector<SensorRecording>& recs = sr.recordings;
  const std::vector<Pose2>& truth = sr.truth;
  CalibrationOptions o = options;
  o.pinned_sensor = sc.sensors.front().name;
  o.pinned_pose = truth[0];
  std::vector<std::unique_ptr<SensorModel>> models;
  out.result = calibrate(recs, o, &models);
  if (std::getenv("CALIB_DEBUG")) {
    // What the scene offers each pair: floor both see (from the true
    // geometry) and how often the simulator put the same person in both
    // sensors' scans within 70 ms of each other (beams hitting them).
    const std::size_t ns = sc.sensors.size();
    std::vector<sim::StaticScene> scenes;
    for (const auto& s : sc.sensors) {
      scenes.emplace_back(sc.world.staticSegments(s.mount_height_m), sc.world.staticCircles(s.mount_height_m));
    }
    const Eigen::Vector2d wlo = sc.world.boundsMin(), whi = sc.world.boundsMax();
    for (const auto& s : sc.sensors) {
      std::printf("  scene %s at (%.2f %.2f %.1f deg) fov %.0f res %.2f deg %.0f Hz range %.0f m\n", s.name.c_str(),
                  s.pose.x, s.pose.y, geometry::radToDeg(s.pose.yaw), s.fov_deg, s.resolution_deg, s.rate_hz,
                  s.range_max_m);
    }
    for (std::size_t a = 0; a < ns; ++a) {
      for (std::size_t b = a + 1; b < ns; ++b) {
        int cells = 0;
        for (double x = wlo.x() + 0.125; x < whi.x(); x += 0.25) {
          for (double y = wlo.y() + 0.125; y < whi.y(); y += 0.25) {
            const Eigen::Vector2d p(x, y);
            if (sc.world.clearance(p) < 0.5) continue;
            cells += seesFloor(sc.sensors[a], scenes[a], p) && seesFloor(sc.sensors[b], scenes[b], p);
          }
        }
        // Simultaneous sightings of the same person.
        int both = 0, seen_a = 0;
        std::vector<std::size_t> idx_b;
        for (std::size_t k = 0; k < sim_out.scans.size(); ++k) {
          if (sim_out.scans[k].sensor == sc.sensors[b].name) idx_b.push_back(k);
        }
        for (std::size_t k = 0; k < sim_out.scans.size(); ++k) {
          if (sim_out.scans[k].sensor != sc.sensors[a].name) continue;
          const int64_t t = sim_out.scans[k].stamp_ns;
          for (int64_t id : sim_out.scan_hits[k]) {
            ++seen_a;
            bool hit = false;
            for (std::size_t kb : idx_b) {
              if (std::llabs(sim_out.scans[kb].stamp_ns - t) > 70000000LL) continue;
              for (int64_t id2 : sim_out.scan_hits[kb]) hit = hit || id2 == id;
            }
            both += hit;
          }
        }
        std::printf("  scene %s-%s co-visible floor %.1f m2; person-sightings of %s %d, also seen by %s %d\n",
                    sc.sensors[a].name.c_str(), sc.sensors[b].name.c_str(), cells * 0.0625, sc.sensors[a].name.c_str(),
                    seen_a, sc.sensors[b].name.c_str(), both);
      }
    }
  }
  if (std::getenv("CALIB_DEBUG")) {
    // The landscape at the truth next to the chosen pose (debugging aid).
    const JointScorer js(models, o);
    std::vector<bool> placed(truth.size(), true);
    for (const auto& e : out.result.edges) {
      const Pose2 t = truth[e.i].inverse() * truth[e.j];
      std::printf("  edge %d-%d %s ov %.2f amb %d people inliers %d amb %d (err %.2f m %.1f deg) tree %d err %.2f m %.1f deg\n",
                  e.i, e.j, e.source.c_str(), e.static_overlap, e.static_ambiguous, e.people_inliers,
                  e.people_ambiguous, std::hypot(e.T_i_j_people.x - t.x, e.T_i_j_people.y - t.y),
                  geometry::radToDeg(geometry::wrapAngle(e.T_i_j_people.yaw - t.yaw)), e.in_tree,
                  std::hypot(e.T_i_j.x - t.x, e.T_i_j.y - t.y), geometry::radToDeg(geometry::wrapAngle(e.T_i_j.yaw - t.yaw)));
    }
    {
      // Every free sensor at its true pose (relative to the pinned one) against the pinned one.
      std::vector<bool> mv(truth.size(), true);
      mv[0] = false;
      const auto& T = out.result.T_site_sensor;
      const Pose2 G = T[0] * truth[0].inverse() * truth[1] * T[1].inverse();
      std::vector<Pose2> Tt = T;
      for (std::size_t i = 1; i < truth.size(); ++i) Tt[i] = T[0] * truth[0].inverse() * truth[i];
      const auto ec = js.evaluate(mv, Pose2(), T, placed);
      const auto et = js.evaluate(mv, Pose2(), Tt, placed);
      std::printf("  %s (pinned) fov %.0f range %.0f true (%.2f %.2f %.1f) points %zu samples %zu detect %.1f m\n",
                  sc.sensors[0].name.c_str(), sc.sensors[0].fov_deg, sc.sensors[0].range_max_m, truth[0].x, truth[0].y,
                  geometry::radToDeg(truth[0].yaw), models[0]->env.points.size(), models[0]->samples.size(),
                  models[0]->samples.detect_range_m);
      std::printf("  group chosen walls %.0f/%d people %d/%d shared %d | group at truth walls %.0f/%d people %d/%d shared %d (G %.2f %.2f %.1f)\n",
                  ec.walls.matched, ec.walls.conflicts, ec.people.agree, ec.people.expected, ec.people.shared_people,
                  et.walls.matched, et.walls.conflicts, et.people.agree, et.people.expected, et.people.shared_people,
                  G.x, G.y, geometry::radToDeg(G.yaw));
    }
    for (std::size_t i = 1; i < truth.size(); ++i) {
      const auto& q = out.result.quality[i];
      const auto& T = out.result.T_site_sensor;
      std::vector<bool> mv(truth.size(), false);
      mv[i] = true;
      const Pose2 at_truth = T[0] * truth[0].inverse() * truth[i];
      const auto ec = js.evaluate(mv, Pose2(), T, placed);
      const auto et = js.evaluate(mv, at_truth * T[i].inverse(), T, placed);
      std::printf("  %s fov %.0f range %.0f true (%.2f %.2f %.1f) points %zu samples %zu\n", sc.sensors[i].name.c_str(),
                  sc.sensors[i].fov_deg, sc.sensors[i].range_max_m, truth[i].x, truth[i].y,
                  geometry::radToDeg(truth[i].yaw), models[i]->env.points.size(), models[i]->samples.size());
      std::printf("  %s chosen walls %.0f/%d people %d/%d shared %d | truth walls %.0f/%d people %d/%d shared %d | %s\n",
                  sc.sensors[i].name.c_str(), ec.walls.matched, ec.walls.conflicts, ec.people.agree,
                  ec.people.expected, ec.people.shared_people, et.walls.matched, et.walls.conflicts, et.people.agree,
                  et.people.expected, et.people.shared_people, q.warning.c_str());
      if (std::getenv("CALIB_DEBUG_SEARCH")) {
        for (std::size_t m = 0; m < truth.size(); ++m) {
          if (m == i) continue;
          CorrelativeSearchOptions so = o.search;
          so.candidates = std::atoi(std::getenv("CALIB_DEBUG_SEARCH"));
          const PairMatch pm = correlativeSearch(models[m]->env, models[m]->field, models[i]->env, models[i]->field, so);
          const Pose2 t_mi = truth[m].inverse() * truth[i];
          int rank = -1;
          for (std::size_t k = 0; k < pm.ranked.size() && rank < 0; ++k) {
            const Pose2& h = pm.ranked[k].first;
            if (std::hypot(h.x - t_mi.x, h.y - t_mi.y) < 0.3 &&
                std::abs(geometry::wrapAngle(h.yaw - t_mi.yaw)) < geometry::degToRad(3.0))
              rank = static_cast<int>(k);
          }
          std::printf("    search %zu-%zu candidates %d ranked %zu: truth at rank %d\n", m, i, so.candidates,
                      pm.ranked.size(), rank);
        }
      }
      for (std::size_t m = 0; m < truth.size(); ++m) {
        if (m == i) continue;
        const PeopleEvidence pe = js.pairPeople(static_cast<int>(m), T[m], static_cast<int>(i), T[i]);
        const Pose2 tm = T[0] * truth[0].inverse() * truth[m], ti = T[0] * truth[0].inverse() * truth[i];
        const PeopleEvidence pt = js.pairPeople(static_cast<int>(m), tm, static_cast<int>(i), ti);
        std::printf("    pair %s-%s people %d/%d shared %d; both at truth %d/%d shared %d; samples %zu/%zu detect range %.1f/%.1f m\n",
                    sc.sensors[m].name.c_str(), sc.sensors[i].name.c_str(), pe.agree, pe.expected, pe.shared_people,
                    pt.agree, pt.expected, pt.shared_people, models[m]->samples.size(), models[i]->samples.size(),
                    models[m]->samples.detect_range_m, models[i]->samples.detect_range_m);
      }
      for (const auto& h : q.alternatives) {
        std::printf("    alt (%.2f %.2f %.1f) walls %.0f/%d people %d/%d ruled_out %d %s\n", h.T_site_sensor.x,
                    h.T_site_sensor.y, geometry::radToDeg(h.T_site_sensor.yaw), h.matched_points, h.conflicts,
                    h.people.agree, h.people.expected, h.ruled_out_by_people ? 1 : 0, h.relation.c_str());
      }
    }
  }
  if (std::getenv("CALIB_DEBUG_PEOPLE")) {
    // Each tracklet centroid against the nearest true body centre, in the
    // sensor's frame: along the line of sight (+ away from the sensor) and
    // across it, by range.
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const int nb = 4;
      double sr[nb] = {0}, srr[nb] = {0}, st[nb] = {0}, stt[nb] = {0};
      int cnt[nb] = {0};
      for (const auto& tr : models[i]->tracks) {
        for (std::size_t k = 0; k < tr.stamp_ns.size(); ++k) {
          const double t = static_cast<double>(tr.stamp_ns[k] - sc.epoch_ns) * 1e-9;
          const Eigen::Vector2d m = truth[i] * tr.position_m[k];
          double best = 0.5;
          Eigen::Vector2d c(0, 0);
          for (const auto& person : sc.people) {
            const sim::BodyParts b = person.at(t);
            if (b.present && (b.center - m).norm() < best) {
              best = (b.center - m).norm();
              c = b.center;
            }
          }
          if (best >= 0.5) continue;
          if (std::getenv("CALIB_DEBUG_LEGS") && tr.legs[k] != std::atoi(std::getenv("CALIB_DEBUG_LEGS"))) continue;
          const Eigen::Vector2d e = truth[i].rotation().transpose() * (m - c);
          const Eigen::Vector2d los = tr.position_m[k].normalized();
          const double range = tr.position_m[k].norm();
          const int bin = std::min(nb - 1, static_cast<int>(range / 3.0));
          const double er = e.dot(los), et = los.x() * e.y() - los.y() * e.x();
          sr[bin] += er;
          srr[bin] += er * er;
          st[bin] += et;
          stt[bin] += et * et;
          ++cnt[bin];
        }
      }
      for (std::size_t j = i + 1; j < truth.size(); ++j) {
        const std::vector<CentroidPair> pairs = timeAlignedPairs(models[i]->tracks, models[j]->tracks, o.people);
        const Pose2 t_ij = truth[i].inverse() * truth[j];
        std::vector<Eigen::Vector2d> pa, pb, pa2, pb2;
        for (const auto& c : pairs) {
          if ((c.a_i - t_ij * c.b_j).norm() > 0.3) continue;
          pa.push_back(c.a_i);
          pb.push_back(c.b_j);
        }
        const Pose2 f = rigidFit(pa, pb);
        std::printf("  people-only fit %s-%s at truth: %zu pairs, off %.2f cm %.3f deg\n", sc.sensors[i].name.c_str(),
                    sc.sensors[j].name.c_str(), pa.size(), 100 * std::hypot(f.x - t_ij.x, f.y - t_ij.y),
                    geometry::radToDeg(geometry::wrapAngle(f.yaw - t_ij.yaw)));
      }
      for (int bin = 0; bin < nb; ++bin) {
        if (!cnt[bin]) continue;
        const double n = cnt[bin];
        std::printf("  centroids %s range %d-%d m: %4d samples, along sight mean %+5.1f sd %4.1f cm, across mean %+5.1f sd %4.1f cm\n",
                    sc.sensors[i].name.c_str(), 3 * bin, 3 * bin + 3, cnt[bin], 100 * sr[bin] / n,
                    100 * std::sqrt(std::max(0.0, srr[bin] / n - sr[bin] * sr[bin] / n / n)), 100 * st[bin] / n,
                    100 * std::sqrt(std::max(0.0, stt[bin] / n - st[bin] * st[bin] / n / n)));
      }
    }
  }
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const simtest::PoseError e = simtest::relativeError(out.result.T_site_sensor, truth, i);
    SensorOutcome so;
    so.sensor = sc.sensors[i].name;
    so.error_m = e.m;
    so.error_deg = e.deg;
    so.well_constrained = out.result.quality[i].well_constrained;
    so.verdict = out.result.quality[i].verdict;
    out.sensors.push_back(so);
  }
  out.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return out;
}

}  // namespace laflector::calibration::hard
