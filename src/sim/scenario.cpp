#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "sim/rng.h"

namespace laflector::sim {

int SensorSpec::beamCount() const {
  if (fov_deg >= 360.0 - 1e-9) return static_cast<int>(std::lround(360.0 / resolution_deg));
  return static_cast<int>(std::lround(fov_deg / resolution_deg)) + 1;
}
float SensorSpec::angleMinRad() const {
  const double half = geometry::degToRad(std::min(fov_deg, 360.0)) * 0.5;
  return static_cast<float>(clockwise ? half : -half);
}
float SensorSpec::angleIncrementRad() const {
  const double inc = geometry::degToRad(resolution_deg);
  return static_cast<float>(clockwise ? -inc : inc);
}

namespace {

using Eigen::Vector2d;

const std::vector<std::string> kNames = {"single", "two",   "crossing", "behind", "multi",  "crowd",
                                         "standing", "faults", "pairs", "queue", "groups", "closepass",
                                         "robot", "robot_empty"};

struct Box2 {
  Vector2d lo, hi;
};

BodySize randomBody(Rng& r) {
  BodySize b;
  b.torso_a_m = r.uniform(0.20, 0.26);
  b.torso_b_m = r.uniform(0.11, 0.15);
  b.leg_radius_m = r.uniform(0.05, 0.07);
  b.hip_half_width_m = r.uniform(0.08, 0.11);
  b.stride_m = r.uniform(1.1, 1.5);
  b.hip_height_m = r.uniform(0.75, 0.9);
  b.shoulder_height_m = r.uniform(1.4, 1.65);
  return b;
}

Person makePerson(int64_t id, Rng& r) {
  Person p;
  p.id = id;
  p.size = randomBody(r);
  p.gait_phase0_rad = r.uniform(0.0, 2.0 * geometry::kPi);
  p.sway_period_s = r.uniform(3.0, 6.0);
  p.sway_amplitude_m = r.uniform(0.01, 0.02);
  return p;
}

double walkSpeed(Rng& r) { return r.uniform(0.7, 1.4); }

bool segmentClear(const World& w, const Vector2d& a, const Vector2d& b, double margin) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
  for (int i = 0; i <= n; ++i) {
    if (w.clearance(a + (b - a) * (static_cast<double>(i) / n)) < margin) return false;
  }
  return true;
}

Vector2d randomFreePoint(Rng& r, const World& w, const Box2& box, double margin) {
  Vector2d p{0, 0};
  for (int i = 0; i < 500; ++i) {
    p = {r.uniform(box.lo.x(), box.hi.x()), r.uniform(box.lo.y(), box.hi.y())};
    if (w.clearance(p) >= margin) return p;
  }
  return p;
}

/// People keep at least this far apart, centre to centre (two torsos of
/// half-width up to 0.26 m side by side, plus a little room) [m].
constexpr double kPersonSpacingM = 0.6;

/// True when walking from `from` (at t0) to `to` at `speed`, then standing
/// there for `stay_s`, keeps kPersonSpacingM from everyone in `others`.
bool clearOfPeople(const std::vector<Person>& others, const Vector2d& from, const Vector2d& to, double t0,
                   double speed, double stay_s) {
  if (others.empty()) return true;
  const double walk_s = (to - from).norm() / speed;
  for (const Person& q : others) {
    double closest = std::numeric_limits<double>::infinity();  // so far: moving apart is allowed
    for (double dt = 0.0; dt <= walk_s + stay_s + 1e-9; dt += 0.1) {
      const Vector2d at = dt < walk_s ? Vector2d(from + (to - from) * (dt / walk_s)) : to;
      const BodyParts b = q.at(t0 + dt);
      if (!b.present) continue;
      const double d = (b.center - at).norm();
      if (d < kPersonSpacingM && d < closest - 1e-3) return false;
      closest = std::min(closest, d);
    }
  }
  return true;
}

/// A random free point of `box` at least kPersonSpacingM from everyone in
/// `others` at time t (the last draw if none is found).
Vector2d freeStart(Rng& r, const World& w, const Box2& box, double margin, const std::vector<Person>& others,
                   double t) {
  Vector2d p = randomFreePoint(r, w, box, margin);
  for (int i = 0; i < 100 && !clearOfPeople(others, p, p, t, 1.0, 0.0); ++i) p = randomFreePoint(r, w, box, margin);
  return p;
}

/// Walks between random free points of `box` until t_end, standing for
/// [stop_min, stop_max] s with probability stop_p at each way-point. Walks
/// and stops that would pass through one of `others` (people planned
/// before) are not taken: real people do not walk through each other.
void randomWalk(PathBuilder& b, Rng& r, const World& w, const Box2& box, double t_end, double stop_p,
                double stop_min, double stop_max, double margin = 0.45, const std::vector<Person>& others = {},
                bool dodge = false) {
  int guard = 0;
  while (b.time() < t_end && guard++ < 1000) {
    Vector2d next = b.position();
    bool found = false;
    if (others.empty()) {  // the draws of the scenarios planned before people avoided each other
      for (int i = 0; i < 100 && !found; ++i) {
        next = randomFreePoint(r, w, box, margin);
        found = (next - b.position()).norm() > 1.5 && segmentClear(w, b.position(), next, margin);
      }
      if (!found) {
        b.stand(1.0);
        continue;
      }
      b.walkTo(next, walkSpeed(r));
      if (r.bernoulli(stop_p)) b.stand(r.uniform(stop_min, stop_max));
      continue;
    }
    const double v = walkSpeed(r);
    const double stop = r.bernoulli(stop_p) ? r.uniform(stop_min, stop_max) : 0.0;
    for (int i = 0; i < 200 && !found; ++i) {
      next = randomFreePoint(r, w, box, margin);
      // After 100 draws a short step aside will do (someone is in the way).
      found = (next - b.position()).norm() > (i < 100 ? 1.5 : 0.5) && segmentClear(w, b.position(), next, margin) &&
              clearOfPeople(others, b.position(), next, b.time(), v,
                            std::max(i < 100 ? stop : 0.0, dodge ? 2.0 : 0.0));
    }
    // dodge: rather than wait where someone planned before will walk, step up to 1 m aside.
    bool dodged = false;
    for (int i = 0; dodge && !found && !dodged && i < 100; ++i) {
      const double a = r.uniform(0.0, 2.0 * geometry::kPi), d = r.uniform(0.3, 1.0);
      const Vector2d aside = b.position() + d * Vector2d(std::cos(a), std::sin(a));
      if (w.clearance(aside) >= margin && segmentClear(w, b.position(), aside, margin) &&
          clearOfPeople(others, b.position(), aside, b.time(), 0.8, 2.0)) {
        b.walkTo(aside, 0.8);
        b.stand(0.5);
        dodged = true;
      }
    }
    if (dodged) continue;
    if (!found) {
      b.stand(0.5);
      continue;
    }
    b.walkTo(next, v);
    if (stop > 0.0) b.stand(stop);
  }
}

Vector2d outside(const Door& d) { return d.mid() - 1.0 * d.inward(); }
Vector2d inside(const Door& d) { return d.mid() + 0.8 * d.inward(); }

SensorSpec sensor(const std::string& name, double x, double y, double yaw_deg, double fov, double res,
                  double rate, double phase, double height, NoReturnStyle style, double range_max) {
  SensorSpec s;
  s.name = name;
  s.topic = "/" + name + "/scan";
  s.pose = geometry::Pose2(x, y, geometry::degToRad(yaw_deg));
  s.fov_deg = fov;
  s.resolution_deg = res;
  s.rate_hz = rate;
  s.phase_s = phase;
  s.mount_height_m = height;
  s.no_return = style;
  s.range_max_m = range_max;
  return s;
}

/// The paper setting: one sensor on each side wall of the room, facing each other.
std::vector<SensorSpec> roomSensors() {
  std::vector<SensorSpec> s;
  s.push_back(sensor("room_west", 0.15, 3.0, 0.0, 360.0, 0.5, 10.0, 0.0, 0.25, NoReturnStyle::kInf, 12.0));
  s.push_back(sensor("room_east", 7.85, 3.0, 180.0, 270.0, 1.0 / 3.0, 15.0, 0.013, 0.22, NoReturnStyle::kNaN, 20.0));
  return s;
}

Scenario base(const std::string& name, int run, uint64_t seed, const std::string& world) {
  Scenario sc;
  sc.name = name;
  sc.run = run;
  sc.seed = seed;
  sc.rng_seed = mixSeed(mixSeed(hashString(name), static_cast<uint64_t>(run)), seed);
  sc.world = loadWorld(builtinWorldPath(world));
  return sc;
}

const Box2 kRoomBox{{0.7, 0.7}, {7.3, 5.3}};

void makeSingle(Scenario& sc, Rng& r) {
  sc.duration_s = 40.0;
  sc.sensors = roomSensors();
  sc.description = "one person walks and stops (positioning: continuous and accurate)";
  Person p = makePerson(1, r);
  PathBuilder b(randomFreePoint(r, sc.world, kRoomBox, 0.6), 0.0);
  b.stand(1.0);
  randomWalk(b, r, sc.world, kRoomBox, sc.duration_s, 0.5, 2.0, 5.0);
  p.phases = b.build();
  sc.people.push_back(p);
}

void makeTwo(Scenario& sc, Rng& r) {
  sc.duration_s = 35.0;
  sc.sensors = roomSensors();
  sc.description = "two people, each in one half of the room: never occlude each other (classification)";
  // Both sensors sit on y = 3: a person in y > 3 can never hide one in y < 3.
  const Box2 north{{0.8, 3.65}, {7.2, 5.3}}, south{{0.8, 0.75}, {7.2, 2.35}};
  for (int i = 0; i < 2; ++i) {
    Person p = makePerson(i + 1, r);
    const Box2& box = i == 0 ? north : south;
    PathBuilder b(randomFreePoint(r, sc.world, box, 0.6), 0.0);
    b.stand(1.0);
    randomWalk(b, r, sc.world, box, sc.duration_s, 0.4, 1.5, 4.0, 0.6);
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeCrossing(Scenario& sc, Rng& r) {
  sc.duration_s = 15.0;
  sc.sensors = roomSensors();
  const double theta = geometry::degToRad(crossingAngleDeg(sc.run));
  sc.crossing_angle_deg = crossingAngleDeg(sc.run);
  sc.description = "two people cross at a given angle (identification)";
  const Vector2d c(4.0, 3.0);
  const double a1 = r.uniform(-0.5 * geometry::kPi, 0.5 * geometry::kPi);
  const double v = r.uniform(0.9, 1.3);
  const double half = 2.5;
  const Vector2d d1(std::cos(a1), std::sin(a1));
  const Vector2d d2(std::cos(a1 + theta), std::sin(a1 + theta));
  Person p1 = makePerson(1, r), p2 = makePerson(2, r);
  const double t_walk = 1.0;
  if (std::abs(theta - geometry::kPi) < 1e-6) {
    // Head-on: parallel lines 0.6 m apart, passing side by side at the centre.
    const Vector2d n(-d1.y(), d1.x());
    PathBuilder b1(c - half * d1 + 0.3 * n, 0.0, a1), b2(c + half * d1 - 0.3 * n, 0.0, a1 + theta);
    b1.stand(t_walk).walkTo(c + half * d1 + 0.3 * n, v).stand(sc.duration_s);
    b2.stand(t_walk).walkTo(c - half * d1 - 0.3 * n, v).stand(sc.duration_s);
    p1.phases = b1.build();
    p2.phases = b2.build();
  } else {
    // The second reaches the crossing point when the first is `lag` past it,
    // which keeps their centres >= 0.55 m apart at the closest.
    const double lag = 0.55 / std::cos(0.5 * theta);
    const bool first_is_1 = r.bernoulli(0.5);
    const double t1 = t_walk + (first_is_1 ? 0.0 : lag / v);
    const double t2 = t_walk + (first_is_1 ? lag / v : 0.0);
    PathBuilder b1(c - half * d1, 0.0, a1), b2(c - half * d2, 0.0, a1 + theta);
    b1.stand(t1).walkTo(c + half * d1, v).stand(sc.duration_s);
    b2.stand(t2).walkTo(c + half * d2, v).stand(sc.duration_s);
    p1.phases = b1.build();
    p2.phases = b2.build();
  }
  sc.people = {p1, p2};
}

void makeBehind(Scenario& sc, Rng& r) {
  sc.duration_s = 20.0;
  sc.sensors = roomSensors();
  sc.description = "one person passes behind a shelf, hidden from both sensors, and comes out on the same course";
  Obstacle shelf;
  shelf.name = "shelf";
  shelf.kind = Obstacle::Kind::kBox;
  shelf.center = {4.0, 3.8};
  shelf.size_m = {4.0, 0.4};
  shelf.height_m = 1.8;
  sc.world.obstacles.push_back(shelf);
  const double y = r.uniform(4.45, 4.65);
  const double v = r.uniform(0.8, 1.2);
  const bool west_to_east = r.bernoulli(0.5);
  const Vector2d a(west_to_east ? 0.8 : 7.2, y), b(west_to_east ? 7.2 : 0.8, y);
  Person p = makePerson(1, r);
  PathBuilder pb(a, 0.0, west_to_east ? 0.0 : geometry::kPi);
  pb.stand(1.0).walkTo(b, v).stand(r.uniform(1.0, 2.0)).walkTo(a, v).stand(sc.duration_s);
  p.phases = pb.build();
  sc.people.push_back(p);
}

void makeMulti(Scenario& sc, Rng& r) {
  sc.duration_s = 60.0;
  sc.description = "4 sensors with partial overlaps (one at torso height), 6 people, furniture, sitting, door";
  sc.sensors.push_back(sensor("lab_sw", 0.2, 0.2, 45.0, 270.0, 0.5, 15.0, 0.0, 0.25, NoReturnStyle::kInf, 12.0));
  auto ne = sensor("lab_ne", 9.8, 7.8, -135.0, 270.0, 1.0 / 3.0, 15.0, 0.021, 0.22, NoReturnStyle::kNaN, 20.0);
  ne.clockwise = true;  // like the MiR lasers: angle_min = +135 deg, negative increment
  sc.sensors.push_back(ne);
  sc.sensors.push_back(sensor("lab_se", 9.8, 0.2, 135.0, 180.0, 0.5, 10.0, 0.037, 0.28, NoReturnStyle::kZero, 10.0));
  auto torso = sensor("lab_torso", 5.0, 4.0, 0.0, 360.0, 0.5, 10.0, 0.05, 1.1, NoReturnStyle::kInf, 12.0);
  torso.range_min_m = 0.25;  // mounted on the pillar (radius 0.2)
  sc.sensors.push_back(torso);
  const World& w = sc.world;
  const Door& door = w.doors.at(0);
  const Box2 room{{0.6, 0.6}, {9.4, 7.4}};
  // 1: comes in, sits at chair 1, gets up and leaves.
  {
    Person p = makePerson(1, r);
    PathBuilder b(outside(door), r.uniform(0.0, 3.0));
    b.walkTo(inside(door), walkSpeed(r)).walkTo({1.2, 0.9}, walkSpeed(r)).walkTo(w.seats.at(0), 0.6);
    b.sit(r.uniform(18.0, 25.0)).stand(1.0).walkTo({1.2, 0.9}, 0.8).walkTo(inside(door), walkSpeed(r));
    b.walkTo(outside(door), walkSpeed(r));
    p.phases = b.build();
    sc.people.push_back(p);
  }
  // 2: sits at chair 3 from the start, stands up at ~25 s and walks around.
  {
    Person p = makePerson(2, r);
    PathBuilder b(w.seats.at(2), 0.0, -0.5 * geometry::kPi);
    b.sit(r.uniform(20.0, 30.0)).stand(1.0).walkTo({4.2, 6.9}, 0.7);
    randomWalk(b, r, w, room, sc.duration_s, 0.3, 2.0, 5.0, 0.45, sc.people);
    p.phases = b.build();
    sc.people.push_back(p);
  }
  // 3: stands at the counter for ~30 s, then walks.
  {
    Person p = makePerson(3, r);
    PathBuilder b({r.uniform(6.5, 8.5), 6.6}, 0.0, 0.5 * geometry::kPi);
    b.stand(r.uniform(25.0, 35.0));
    randomWalk(b, r, w, room, sc.duration_s, 0.3, 2.0, 5.0, 0.45, sc.people);
    p.phases = b.build();
    sc.people.push_back(p);
  }
  // 4: enters at ~10 s, walks, leaves at ~50 s.
  {
    Person p = makePerson(4, r);
    PathBuilder b(outside(door), r.uniform(8.0, 12.0));
    b.walkTo(inside(door), walkSpeed(r));
    randomWalk(b, r, w, room, r.uniform(40.0, 48.0), 0.3, 2.0, 4.0, 0.45, sc.people);
    // Back to the door over clear ground, waiting for whoever is in the way.
    auto walkOn = [&](const Vector2d& to, double v) {
      for (int i = 0; i < 20 && !clearOfPeople(sc.people, b.position(), to, b.time(), v, 0.0); ++i) b.stand(0.5);
      b.walkTo(to, v);
    };
    if (!segmentClear(w, b.position(), inside(door), 0.4)) walkOn({5.5, 4.0 + (b.position().y() > 4 ? 1 : -1)}, 1.0);
    walkOn({1.0, 4.0}, walkSpeed(r));
    walkOn(inside(door), walkSpeed(r));
    b.walkTo(outside(door), walkSpeed(r));
    p.phases = b.build();
    sc.people.push_back(p);
  }
  // 5, 6: walk about with stops.
  for (int id = 5; id <= 6; ++id) {
    Person p = makePerson(id, r);
    PathBuilder b(freeStart(r, w, room, 0.6, sc.people, 0.0), 0.0);
    randomWalk(b, r, w, room, sc.duration_s, 0.4, 1.0, 6.0, 0.45, sc.people);
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeCrowd(Scenario& sc, Rng& r) {
  sc.duration_s = 60.0;
  sc.description = "6 sensors, 30 people in a 20 x 15 m hall with stands: density, occlusion, entries and exits";
  const double H = 0.25;
  sc.sensors.push_back(sensor("hall_sw", 0.2, 0.2, 45.0, 270.0, 0.5, 15.0, 0.000, H, NoReturnStyle::kInf, 25.0));
  sc.sensors.push_back(sensor("hall_se", 19.8, 0.2, 135.0, 270.0, 0.5, 15.0, 0.011, H, NoReturnStyle::kNaN, 25.0));
  sc.sensors.push_back(sensor("hall_ne", 19.8, 14.8, -135.0, 270.0, 0.5, 15.0, 0.022, H, NoReturnStyle::kInf, 25.0));
  sc.sensors.push_back(sensor("hall_nw", 0.2, 14.8, -45.0, 270.0, 0.5, 15.0, 0.033, H, NoReturnStyle::kZero, 25.0));
  sc.sensors.push_back(sensor("hall_s", 10.0, 0.15, 90.0, 180.0, 0.5, 10.0, 0.050, H, NoReturnStyle::kInf, 20.0));
  sc.sensors.push_back(sensor("hall_n", 10.0, 14.85, -90.0, 180.0, 0.5, 10.0, 0.075, H, NoReturnStyle::kNaN, 20.0));
  const World& w = sc.world;
  const Box2 hall{{0.6, 0.6}, {19.4, 14.4}};
  std::vector<Vector2d> stand_fronts;
  for (const auto& z : w.zones) {
    Vector2d c(0, 0);
    for (const auto& p : z.polygon) c += p;
    stand_fronts.push_back(c / static_cast<double>(z.polygon.size()));
  }
  // Where nobody else (already planned) stands within 0.7 m during [t0, t1].
  auto spaceFree = [&](const Vector2d& at, double t0, double t1) {
    for (const auto& q : sc.people) {
      for (double t = t0; t <= t1 + 1e-9; t += 0.5) {
        const BodyParts b = q.at(t);
        if (b.present && (b.center - at).norm() < 0.7) return false;
      }
    }
    return true;
  };
  for (int id = 1; id <= 30; ++id) {
    Person p = makePerson(id, r);
    const bool enters = id > 20;
    const bool leaves = id <= 8;
    const Door& door = w.doors.at(r.uniformInt(w.doors.size()));
    const double t_leave = leaves ? r.uniform(15.0, 38.0) : sc.duration_s;
    Vector2d start = outside(door);
    if (!enters) {
      for (int i = 0; i < 100; ++i) {
        start = randomFreePoint(r, w, hall, 0.6);
        if (spaceFree(start, 0.0, 0.0)) break;
      }
    }
    PathBuilder b(start, enters ? r.uniform(1.0, 40.0) : 0.0);
    if (enters) b.walkTo(inside(door), walkSpeed(r));
    int guard = 0;
    while (b.time() < t_leave && guard++ < 200) {
      // Half the time visit a stand front and linger, else wander.
      Vector2d next = b.position();
      bool stand = r.bernoulli(0.5);
      bool found = false;
      const double v = walkSpeed(r);
      double stop = 0.0;
      for (int i = 0; i < 100 && !found; ++i) {
        next = stand ? Vector2d(stand_fronts[r.uniformInt(stand_fronts.size())] +
                                Vector2d(r.uniform(-1.2, 1.2), r.uniform(-0.5, 0.5)))
                     : randomFreePoint(r, w, hall, 0.5);
        stop = stand ? r.uniform(3.0, 15.0) : (r.bernoulli(0.3) ? r.uniform(1.0, 3.0) : 0.0);
        const double arrive = b.time() + (next - b.position()).norm() / v;
        found = (next - b.position()).norm() > 1.5 && w.clearance(next) >= 0.45 &&
                segmentClear(w, b.position(), next, 0.45) && spaceFree(next, arrive, arrive + stop);
        if (!found && i > 50) stand = false;
      }
      if (!found) {
        b.stand(1.0);
        continue;
      }
      // A leaver heads for the door instead of a visit that would end after t_leave.
      if (leaves && b.time() + (next - b.position()).norm() / v + stop > t_leave) break;
      b.walkTo(next, v);
      b.stand(stop);
    }
    if (leaves) {
      // The nearer door.
      const Door* exit_ptr = &w.doors.front();
      for (const auto& d : w.doors) {
        if ((d.mid() - b.position()).norm() < (exit_ptr->mid() - b.position()).norm()) exit_ptr = &d;
      }
      const Door& exit = *exit_ptr;
      // Via a clear way-point near the exit.
      const Vector2d via = exit.mid() + 2.5 * exit.inward() + Vector2d(0, r.uniform(-2.0, 2.0));
      if (!segmentClear(w, b.position(), via, 0.4)) {
        const Vector2d mid(b.position().x(), b.position().y() < 7.5 ? 5.5 : 9.5);
        b.walkTo(mid, walkSpeed(r));
      }
      b.walkTo(via, walkSpeed(r)).walkTo(inside(exit), walkSpeed(r)).walkTo(outside(exit), walkSpeed(r));
    }
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeStanding(Scenario& sc, Rng& r) {
  sc.duration_s = 240.0;
  sc.sensors = roomSensors();
  sc.description = "people who stand still for minutes (with small sway) beside one who walks";
  const Door& door = sc.world.doors.at(0);
  {
    Person p = makePerson(1, r);
    PathBuilder b(outside(door), 2.0);
    b.walkTo(inside(door), walkSpeed(r)).walkTo({r.uniform(2.5, 3.5), r.uniform(3.8, 4.6)}, walkSpeed(r));
    b.stand(r.uniform(150.0, 170.0));
    b.walkTo({2.0, 2.0}, walkSpeed(r)).walkTo(inside(door), walkSpeed(r)).walkTo(outside(door), walkSpeed(r));
    p.phases = b.build();
    sc.people.push_back(p);
  }
  {
    Person p = makePerson(2, r);
    PathBuilder b({r.uniform(5.5, 6.5), r.uniform(1.5, 2.2)}, 0.0, geometry::kPi);
    b.stand(r.uniform(190.0, 210.0));
    randomWalk(b, r, sc.world, kRoomBox, sc.duration_s, 0.3, 2.0, 5.0, 0.45, sc.people);
    p.phases = b.build();
    sc.people.push_back(p);
  }
  {
    Person p = makePerson(3, r);
    PathBuilder b(freeStart(r, sc.world, kRoomBox, 0.6, sc.people, 0.0), 0.0);
    randomWalk(b, r, sc.world, kRoomBox, sc.duration_s, 0.3, 2.0, 8.0, 0.45, sc.people);
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeFaults(Scenario& sc, Rng& r) {
  sc.duration_s = 40.0;
  sc.sensors = roomSensors();
  sc.description = "a sensor stops for 8 s, stamp jitter, truncated scans, random no-returns";
  auto& a = sc.sensors.at(0);
  a.dropout_probability = 0.03;
  a.no_return = NoReturnStyle::kNaN;
  const double t_stop = r.uniform(10.0, 16.0);
  a.faults.push_back({Fault::Kind::kStop, t_stop, t_stop + 8.0, 0.0, 1.0});
  auto& b = sc.sensors.at(1);
  b.dropout_probability = 0.02;
  b.no_return = NoReturnStyle::kZero;
  b.faults.push_back({Fault::Kind::kJitter, 0.0, sc.duration_s, 0.004, 1.0});
  b.faults.push_back({Fault::Kind::kTruncate, 25.0, 35.0, 0.0, 0.1});
  for (int id = 1; id <= 2; ++id) {
    Person p = makePerson(id, r);
    PathBuilder pb(freeStart(r, sc.world, kRoomBox, 0.6, sc.people, 0.0), 0.0);
    randomWalk(pb, r, sc.world, kRoomBox, sc.duration_s, 0.3, 1.0, 3.0, 0.45, sc.people);
    p.phases = pb.build();
    sc.people.push_back(p);
  }
}

/// A closed rectangular room [0, w] x [0, d] with no furniture.
World plainRoom(const std::string& name, double w, double d) {
  World world;
  world.name = name;
  world.walls.push_back({{0, 0}, {w, 0}, {w, d}, {0, d}, {0, 0}});
  return world;
}

/// Person on a recorded path of samples (finishPath'd here), present over
/// the samples' whole span.
void setPath(Person& p, std::vector<PathSample> samples) {
  finishPath(samples);
  p.path = std::move(samples);
  p.path_from_s = p.path.front().t_s;
  p.path_until_s = p.path.back().t_s;
}

void makePairs(Scenario& sc, Rng& r) {
  sc.duration_s = 40.0;
  const double W = 14.0, D = 8.0;
  sc.world = plainRoom("sim_pairs", W, D);
  sc.sensors = perimeterSensors({0, 0}, {W, D}, 4, "lidar");
  static const double kSeparation[] = {0.45, 0.5, 0.55, 0.6, 0.7};
  const double sep = kSeparation[sc.run - 1];
  sc.design_distance_m = sep;
  sc.description = "6 pairs walk side by side (centres " + std::to_string(sep).substr(0, 4) +
                   " m apart) across a 14 x 8 m room in three lanes, 4 sensors";
  // Three lanes 2 m apart, alternating direction; two pairs per lane at the lane's speed.
  int64_t id = 1, group = 1;
  for (int lane = 0; lane < 3; ++lane) {
    const double y0 = 2.0 + 2.0 * lane + r.uniform(-0.1, 0.1);
    const double dir = lane % 2 == 0 ? 1.0 : -1.0;
    const double v = r.uniform(0.9, 1.3);
    double t_start = r.uniform(0.0, 4.0);
    for (int k = 0; k < 2; ++k, ++group) {
      // The pair's centre weaves gently (0.2 m, 6 m wavelength); members sit +-sep/2 along its normal.
      const double phase = r.uniform(0.0, 2.0 * geometry::kPi), A = 0.2, L = 6.0;
      const double x0 = dir > 0 ? 0.8 : W - 0.8, len = W - 1.6;
      Person a = makePerson(id++, r), b = makePerson(id++, r);
      a.group = b.group = group;
      std::vector<PathSample> sa, sb;
      for (double u = 0.0;; u = std::min(u + 0.1 * v, len)) {  // u: distance along the lane
        const double t = t_start + u / v;
        const double w = 2.0 * geometry::kPi * u / L + phase;
        const Vector2d c(x0 + dir * u, y0 + A * std::sin(w));
        const Vector2d tangent = Vector2d(dir, A * 2.0 * geometry::kPi / L * std::cos(w)).normalized();
        const Vector2d n(-tangent.y(), tangent.x());
        PathSample q;
        q.t_s = t;
        q.p = c + 0.5 * sep * n;
        sa.push_back(q);
        q.p = c - 0.5 * sep * n;
        sb.push_back(q);
        if (u >= len) break;
      }
      setPath(a, std::move(sa));
      setPath(b, std::move(sb));
      sc.people.push_back(std::move(a));
      sc.people.push_back(std::move(b));
      t_start += r.uniform(12.0, 16.0);
    }
  }
}

void makeQueue(Scenario& sc, Rng& r) {
  sc.duration_s = 35.0;
  const double W = 16.0, D = 2.7;
  sc.world = plainRoom("sim_corridor", W, D);
  // The counting line across the corridor at the sensor (the "room" is east of it).
  sc.world.doors.push_back({"line", {W / 2, D}, {W / 2, 0.0}});
  // Like the counting recordings: one wall-mounted 180 deg sensor, 512 beams, 5.6 m, 10 Hz.
  SensorSpec s = sensor("corridor", W / 2, 0.05, 90.0, 180.0, 180.0 / 511.0, 10.0, 0.0, 0.25, NoReturnStyle::kInf, 5.6);
  s.range_min_m = 0.02;
  sc.sensors = {s};
  const bool east = sc.run % 2 == 1;
  const double spacing = r.uniform(1.0, 1.4), v = r.uniform(0.9, 1.2);
  sc.design_distance_m = spacing;
  sc.description = "15 people walk in single file (" + std::to_string(spacing).substr(0, 4) +
                   " m apart) along a 2.7 m corridor past one sensor";
  const double x0 = east ? 0.6 : W - 0.6, x1 = east ? W - 0.6 : 0.6;
  // Until the last one has walked the corridor (at most 1 + 14 x 1.4 / 0.9 + 14.8 / 0.9 + 1 ~ 40 s).
  sc.duration_s = std::ceil(1.0 + 14 * spacing / v + 1.05 * std::abs(x1 - x0) / v + 1.0);
  for (int i = 0; i < 15; ++i) {
    Person p = makePerson(i + 1, r);
    // Lanes across the corridor drift slowly: a walker's y at the start and at the end.
    const double ya = D / 2 + r.uniform(-0.35, 0.35), yb = D / 2 + r.uniform(-0.35, 0.35);
    PathBuilder b({x0, ya}, 1.0 + i * spacing / v, east ? 0.0 : geometry::kPi);
    b.walkTo({0.5 * (x0 + x1), 0.5 * (ya + yb)}, v).walkTo({x1, yb}, v);
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeGroups(Scenario& sc, Rng& r) {
  sc.duration_s = 180.0;
  const double W = 12.0, D = 9.0;
  sc.world = plainRoom("sim_groups", W, D);
  sc.sensors = perimeterSensors({0, 0}, {W, D}, 4, "lidar");
  sc.description = "three groups stand talking for minutes (one from the first scan to the last, one gathers, one leaves) while 4 people walk around them";
  const Box2 room{{0.7, 0.7}, {W - 0.7, D - 0.7}};
  int64_t id = 1;
  // Members on a circle around a centre, facing it.
  auto circle = [&](const Vector2d& c, int n, double radius, double rot, int64_t group, double t_from, double t_to,
                    bool walk_in) {
    for (int k = 0; k < n; ++k) {
      const double a = rot + 2.0 * geometry::kPi * k / n;
      const Vector2d at = c + radius * Vector2d(std::cos(a), std::sin(a));
      Person p = makePerson(id++, r);
      p.group = group;
      const double face = a + geometry::kPi;
      if (walk_in) {
        // From a free point 3-5 m away, clear of everyone planned before,
        // arriving one after the other (2 s apart) from t_from.
        const double arrive = t_from + 2.0 * k;
        Vector2d from = at;
        const double v = walkSpeed(r);
        for (int i = 0; i < 200; ++i) {
          const double b = r.uniform(0.0, 2.0 * geometry::kPi), d = r.uniform(3.0, 5.0);
          from = at + d * Vector2d(std::cos(b), std::sin(b));
          const bool inside = from.x() > room.lo.x() && from.x() < room.hi.x() && from.y() > room.lo.y() &&
                              from.y() < room.hi.y();
          const double depart = std::max(0.0, arrive - d / v);
          if (inside && clearOfPeople(sc.people, from, from, 0.0, v, depart) &&
              clearOfPeople(sc.people, from, at, depart, v, t_to - arrive))
            break;
        }
        // Waits there from the first scan, then walks over.
        PathBuilder b(from, 0.0);
        b.stand(std::max(0.0, arrive - (at - from).norm() / v));
        b.walkTo(at, v).face(face).stand(t_to - b.time());
        p.phases = b.build();
      } else {
        PathBuilder b(at, t_from, face);
        b.stand(t_to - t_from);
        if (t_to < sc.duration_s) randomWalk(b, r, sc.world, room, sc.duration_s, 0.2, 2.0, 4.0, 0.45, sc.people, true);
        p.phases = b.build();
      }
      sc.people.push_back(p);
    }
  };
  const int n_a = 2 + static_cast<int>(r.uniformInt(3)), n_b = 2 + static_cast<int>(r.uniformInt(2));
  const int n_c = 3 + static_cast<int>(r.uniformInt(2));
  // Planned in this order so that each avoids those before: A stands from
  // the first scan to the last; C gathers at 10-20 s and stays; B stands
  // from the first scan, leaves after 100-130 s and walks about.
  const Vector2d a_at(r.uniform(3.0, 4.0), r.uniform(5.8, 6.8)), b_at(r.uniform(8.0, 9.0), r.uniform(6.0, 7.0));
  const Vector2d c_at(r.uniform(5.5, 6.5), r.uniform(2.2, 2.8));
  const double a_rot = r.uniform(0, 6.3), b_rot = r.uniform(0, 6.3), c_rot = r.uniform(0, 6.3);
  const double c_from = r.uniform(10.0, 20.0), b_until = r.uniform(100.0, 130.0);
  circle(a_at, n_a, 0.45, a_rot, 1, 0.0, sc.duration_s, false);
  // B is in place from the start: C's walkers-in keep clear of it.
  std::vector<Person> b_placeholders;
  for (int k = 0; k < n_b; ++k) {
    const double a = b_rot + 2.0 * geometry::kPi * k / n_b;
    Person q;
    PathBuilder pb(b_at + 0.42 * Vector2d(std::cos(a), std::sin(a)), 0.0);
    pb.stand(b_until);
    q.phases = pb.build();
    sc.people.push_back(q);
  }
  circle(c_at, n_c, 0.5, c_rot, 3, c_from, sc.duration_s, true);
  // B's members leave one by one, each keeping clear of those still standing.
  std::vector<Person> b_standing(sc.people.begin() + n_a, sc.people.begin() + n_a + n_b);
  sc.people.erase(sc.people.begin() + n_a, sc.people.begin() + n_a + n_b);
  for (int k = 0; k < n_b; ++k) {
    const double a = b_rot + 2.0 * geometry::kPi * k / n_b;
    Person p = makePerson(id++, r);
    p.group = 2;
    PathBuilder b(b_at + 0.42 * Vector2d(std::cos(a), std::sin(a)), 0.0, a + geometry::kPi);
    b.stand(b_until + 2.0 * k);
    std::vector<Person> others = sc.people;
    for (int j = k + 1; j < n_b; ++j) {
      Person q = b_standing[static_cast<std::size_t>(j)];
      q.phases.back().t1_s = b_until + 2.0 * j;
      others.push_back(q);
    }
    randomWalk(b, r, sc.world, room, sc.duration_s, 0.2, 2.0, 4.0, 0.45, others, true);
    p.phases = b.build();
    sc.people.push_back(p);
  }
  for (int k = 0; k < 4; ++k) {
    Person p = makePerson(id++, r);
    PathBuilder b(freeStart(r, sc.world, room, 0.6, sc.people, 0.0), 0.0);
    randomWalk(b, r, sc.world, room, sc.duration_s, 0.3, 1.0, 4.0, 0.45, sc.people, true);
    p.phases = b.build();
    sc.people.push_back(p);
  }
}

void makeClosePass(Scenario& sc, Rng& r) {
  sc.duration_s = 12.0;
  sc.sensors = roomSensors();
  sc.design_distance_m = 0.3;
  const bool head_on = sc.run <= 3;
  sc.description = head_on ? "two people pass head-on with their centres 0.3 m apart (shoulders turned)"
                           : "one person overtakes another with their centres 0.3 m apart";
  const Vector2d c(4.0, 3.0);
  const double a1 = head_on ? r.uniform(-0.5 * geometry::kPi, 0.5 * geometry::kPi) : r.uniform(-0.5, 0.5);
  const Vector2d d(std::cos(a1), std::sin(a1)), n(-d.y(), d.x());
  Person p1 = makePerson(1, r), p2 = makePerson(2, r);
  // Slim people (turned shoulders): their legs clear each other at 0.3 m.
  for (Person* p : {&p1, &p2}) {
    p->size.hip_half_width_m = 0.08;
    p->size.leg_radius_m = 0.05;
    p->size.torso_a_m = 0.2;
  }
  const double h = 0.5 * sc.design_distance_m, t0 = 1.0;
  if (head_on) {
    // Both reach the centre at the same instant, on parallel lines 0.3 m apart.
    const double v = r.uniform(0.9, 1.3), half = 2.5;
    PathBuilder b1(c - half * d + h * n, 0.0, a1), b2(c + half * d - h * n, 0.0, a1 + geometry::kPi);
    b1.stand(t0).walkTo(c + half * d + h * n, v).stand(sc.duration_s);
    b2.stand(t0).walkTo(c - half * d - h * n, v).stand(sc.duration_s);
    p1.phases = b1.build();
    p2.phases = b2.build();
  } else {
    // Person 2 (faster) draws level with person 1 at the centre.
    const double v1 = r.uniform(0.7, 0.9), v2 = r.uniform(1.3, 1.5), l1 = 2.0, l2 = 2.8;
    PathBuilder b1(c - l1 * d + h * n, 0.0, a1), b2(c - l2 * d - h * n, 0.0, a1);
    b1.stand(t0).walkTo(c + l1 * d + h * n, v1).stand(sc.duration_s);
    b2.stand(t0 + l1 / v1 - l2 / v2).walkTo(c + l2 * d - h * n, v2).stand(sc.duration_s);
    p1.phases = b1.build();
    p2.phases = b2.build();
  }
  sc.people = {p1, p2};
}

}  // namespace

std::vector<SensorSpec> perimeterSensors(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int n,
                                         const std::string& prefix, double range_max_m) {
  if (n < 1 || n > 8) throw ConfigError("sensors: 1..8 LiDARs, not " + std::to_string(n));
  const double H = 0.25, c = 0.2, m = 0.15;
  const Vector2d mid = 0.5 * (lo + hi);
  struct Place {
    const char* name;
    double x, y, yaw_deg, fov;
  };
  const Place places[8] = {{"sw", lo.x() + c, lo.y() + c, 45.0, 270.0},    {"ne", hi.x() - c, hi.y() - c, -135.0, 270.0},
                           {"se", hi.x() - c, lo.y() + c, 135.0, 270.0},   {"nw", lo.x() + c, hi.y() - c, -45.0, 270.0},
                           {"s", mid.x(), lo.y() + m, 90.0, 180.0},        {"n", mid.x(), hi.y() - m, -90.0, 180.0},
                           {"w", lo.x() + m, mid.y(), 0.0, 180.0},         {"e", hi.x() - m, mid.y(), 180.0, 180.0}};
  const NoReturnStyle styles[4] = {NoReturnStyle::kInf, NoReturnStyle::kNaN, NoReturnStyle::kInf, NoReturnStyle::kZero};
  std::vector<SensorSpec> out;
  for (int i = 0; i < n; ++i) {
    const Place& p = places[i];
    out.push_back(sensor(prefix + "_" + p.name, p.x, p.y, p.yaw_deg, p.fov, 0.5, 15.0, 0.008 * i, H, styles[i % 4],
                         range_max_m));
  }
  return out;
}

namespace {

/// The robot's loop around the shelves of sim_robot, counter-clockwise;
/// s = 0 is where the arc of the south-west corner begins.
Route robotRoute() { return Route({{2.5, 2.0}, {13.5, 2.0}, {13.5, 8.0}, {2.5, 8.0}}, true, 1.2); }

/// robot and robot_empty: the platform, its drive, odometry errors and LiDARs.
void makeRobotPlatform(Scenario& sc, Rng& r) {
  sc.duration_s = 60.0;
  PlatformSpec& pf = sc.platform;
  pf.enabled = true;
  pf.route = robotRoute();
  DriveProfile dp;
  dp.s0_m = 1.2 * 0.5 * geometry::kPi + r.uniform(0.5, 1.5);  // on the south leg, heading east
  dp.t_start_s = 2.0;
  dp.cruise_mps = r.uniform(0.5, 0.7);
  dp.stops.push_back({r.uniform(25.0, 35.0), r.uniform(3.0, 5.0)});
  pf.states = drive(pf.route, dp, sc.duration_s, pf.truth_rate_hz);
  OdometryNoise& nz = pf.noise;
  nz.scale_bias = r.uniform(-0.02, 0.02);
  nz.yaw_bias_rad_per_m = geometry::degToRad(r.uniform(-0.3, 0.3));
  const int slips = 1 + (r.bernoulli(0.5) ? 1 : 0);
  for (int i = 0; i < slips; ++i) {
    OdometryNoise::Slip sl;
    sl.t0_s = r.uniform(5.0, 55.0);
    sl.t1_s = sl.t0_s + r.uniform(0.4, 0.8);
    sl.scale = r.uniform(1.3, 1.6);
    sl.yaw_rate_radps = (r.bernoulli(0.5) ? 1.0 : -1.0) * r.uniform(0.1, 0.3);
    nz.slips.push_back(sl);
  }
  // One front LiDAR; runs 4 and 5 add a rear one (clockwise in run 5, like the MiR lasers).
  sc.sensors.push_back(sensor("front", 0.30, 0.0, 0.0, 270.0, 0.5, 15.0, 0.0, 0.25, NoReturnStyle::kInf, 20.0));
  if (sc.run >= 4) {
    auto rear = sensor("rear", -0.30, 0.0, 180.0, 270.0, 1.0 / 3.0, 10.0, 0.031, 0.22, NoReturnStyle::kNaN, 15.0);
    rear.clockwise = sc.run == 5;
    sc.sensors.push_back(rear);
  }
}

/// Arc length of the platform at scenario time t.
double platformS(const PlatformSpec& pf, double t) {
  const double k = std::clamp(t, 0.0, pf.states.back().t_s) * pf.truth_rate_hz;
  return pf.states[std::min(pf.states.size() - 1, static_cast<std::size_t>(std::llround(k)))].s_m;
}

void makeRobot(Scenario& sc, Rng& r) {
  makeRobotPlatform(sc, r);
  sc.description = "a robot with one or two LiDARs drives a loop among people: one walks ahead of it, one beside it "
                   "for a while, some cross its path, some stand (wheel odometry with drift and slips)";
  const PlatformSpec& pf = sc.platform;
  const World& w = sc.world;
  const double T = sc.duration_s;
  int64_t id = 1;
  std::vector<Vector2d> standing;  // where people stand (kept kPersonSpacingM apart)
  auto spotFree = [&](const Vector2d& p) {
    if (w.clearance(p) < 0.4) return false;
    for (const auto& q : standing) if ((q - p).norm() < 1.0) return false;
    return true;
  };
  // 1: walks ahead of the robot (it follows them), swaying a little off the route.
  {
    Person p = makePerson(id++, r);
    const double ahead = r.uniform(1.1, 1.6), sway = r.uniform(0.05, 0.15), period = r.uniform(6.0, 10.0);
    std::vector<PathSample> samples;
    for (double t = 0.0; t <= T + 1e-9; t += 0.1) {
      PathSample q;
      q.t_s = t;
      q.p = pf.route.offset(platformS(pf, t) + ahead, sway * std::sin(2.0 * geometry::kPi * t / period));
      samples.push_back(q);
    }
    setPath(p, std::move(samples));
    sc.people.push_back(p);
  }
  // 2: stands beside the route, walks along with the robot on its left for a while, stays where they part.
  {
    Person p = makePerson(id++, r);
    const double t_join = r.uniform(5.0, 12.0), t_part = t_join + r.uniform(12.0, 20.0);
    const double side = 0.7, lead = r.uniform(-0.1, 0.4);
    std::vector<PathSample> samples;
    for (double t = 0.0; t <= T + 1e-9; t += 0.1) {
      PathSample q;
      q.t_s = t;
      q.p = pf.route.offset(platformS(pf, std::clamp(t, t_join, t_part)) + lead, side);
      samples.push_back(q);
    }
    standing.push_back(samples.back().p);
    setPath(p, std::move(samples));
    sc.people.push_back(p);
  }
  // Standing by the route ahead of the robot for the whole run.
  const int n_stand = 2 + (sc.run % 2);
  for (int i = 0; i < n_stand; ++i) {
    Vector2d at{0, 0};
    bool found = false;
    for (int k = 0; k < 200 && !found; ++k) {
      const double s = platformS(pf, 0.0) + r.uniform(4.0, 30.0);
      at = pf.route.offset(s, (r.bernoulli(0.5) ? 1.0 : -1.0) * r.uniform(1.2, 1.5));
      found = spotFree(at);
    }
    if (!found) continue;
    standing.push_back(at);
    Person p = makePerson(id++, r);
    PathBuilder b(at, 0.0, r.uniform(-geometry::kPi, geometry::kPi));
    b.stand(T);
    p.phases = b.build();
    sc.people.push_back(p);
  }
  // Crossing the route 3.5-5 m ahead of the robot: wait on one side, cross, stay on the other.
  const int n_cross = 3 + (sc.run % 3);
  for (int i = 0; i < n_cross; ++i) {
    for (int k = 0; k < 200; ++k) {
      const double t_c = r.uniform(6.0 + 48.0 * i / n_cross, 6.0 + 48.0 * (i + 1) / n_cross);
      const double s_c = platformS(pf, t_c) + r.uniform(3.5, 5.0);
      const double side = r.bernoulli(0.5) ? 1.0 : -1.0, half = r.uniform(1.2, 1.5);
      const Vector2d a = pf.route.offset(s_c, -side * half), b = pf.route.offset(s_c, side * half);
      if (!spotFree(a) || !spotFree(b) || !segmentClear(w, a, b, 0.35)) continue;
      const double v = walkSpeed(r);
      Person p = makePerson(id++, r);
      PathBuilder pb(a, 0.0);
      pb.face(std::atan2(b.y() - a.y(), b.x() - a.x()));
      pb.stand(std::max(0.1, t_c - 0.5 * (b - a).norm() / v));
      pb.walkTo(b, v);
      pb.stand(std::max(0.1, T - pb.time()));
      p.phases = pb.build();
      sc.people.push_back(p);
      standing.push_back(a);
      standing.push_back(b);
      break;
    }
  }
}

void makeRobotEmpty(Scenario& sc, Rng& r) {
  makeRobotPlatform(sc, r);
  sc.description = "the robot's drive through the furnished floor with nobody there (no confirmed track)";
}

}  // namespace

Person makeRandomPerson(int64_t id, uint64_t seed) {
  Rng r(seed);
  return makePerson(id, r);
}

const std::vector<std::string>& scenarioNames() { return kNames; }

std::string scenarioHelp() {
  std::string list;
  for (const auto& n : kNames) list += (list.empty() ? "" : ", ") + n;
  return "built-in scenario: " + list;
}

double crossingAngleDeg(int run) {
  static const double kAngles[] = {180.0, 180.0, 120.0, 90.0, 60.0};
  return kAngles[std::clamp(run, 1, 5) - 1];
}

Scenario makeScenario(const std::string& name, int run, uint64_t seed) {
  if (std::find(kNames.begin(), kNames.end(), name) == kNames.end()) {
    std::string list;
    for (const auto& n : kNames) list += (list.empty() ? "" : ", ") + n;
    throw ConfigError("unknown scenario '" + name + "' (known: " + list + ")");
  }
  if (run < 1 || run > 5) throw ConfigError("scenario '" + name + "': run must be 1..5, not " + std::to_string(run));
  const std::string world = name == "multi"                         ? "sim_lab"
                            : name == "crowd"                       ? "sim_hall"
                            : name == "robot" || name == "robot_empty" ? "sim_robot"
                                                                       : "sim_room";
  Scenario sc = base(name, run, seed, world);
  Rng r(mixSeed(sc.rng_seed, 0x7261));  // trajectories; noise uses other streams
  if (name == "single") makeSingle(sc, r);
  else if (name == "two") makeTwo(sc, r);
  else if (name == "crossing") makeCrossing(sc, r);
  else if (name == "behind") makeBehind(sc, r);
  else if (name == "multi") makeMulti(sc, r);
  else if (name == "crowd") makeCrowd(sc, r);
  else if (name == "standing") makeStanding(sc, r);
  else if (name == "faults") makeFaults(sc, r);
  else if (name == "pairs") makePairs(sc, r);
  else if (name == "queue") makeQueue(sc, r);
  else if (name == "groups") makeGroups(sc, r);
  else if (name == "closepass") makeClosePass(sc, r);
  else if (name == "robot") makeRobot(sc, r);
  else makeRobotEmpty(sc, r);
  double max_rate = 0.0;
  for (const auto& s : sc.sensors) max_rate = std::max(max_rate, s.rate_hz);
  sc.gt_rate_hz = max_rate > 0 ? max_rate : 10.0;  // at the fastest sensor's rate
  return sc;
}

}  // namespace laflector::sim
