#pragma once
/// @file What bench_tracker and bench_long_run share: the benchmark hall (a
/// 40 x 30 m hall with six pillars, 1-16 LiDARs, people walking between
/// random free points, deterministic seeds), CPU pinning, CPU time, RSS.

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>

#include "geometry/pose2.h"
#include "sim/person.h"
#include "sim/rng.h"
#include "sim/scenario.h"

namespace laflector::bench {

using Eigen::Vector2d;

inline constexpr double kWidthM = 40.0, kDepthM = 30.0;

// Sensor i of the hall: the four corners first (270 deg, facing the centre),
// then three along each wall (180 deg, facing in), so the first 1, 4 or 16
// are a sensible installation of that size.
inline sim::SensorSpec hallSensor(int i, int of, double range_max_m) {
  struct Place {
    double x, y, yaw_deg, fov_deg;
  };
  static const Place kPlaces[16] = {
      {0.2, 0.2, 37, 270},   {39.8, 29.8, -143, 270}, {39.8, 0.2, 143, 270},  {0.2, 29.8, -37, 270},
      {10, 0.15, 90, 180},   {20, 0.15, 90, 180},     {30, 0.15, 90, 180},    {10, 29.85, -90, 180},
      {20, 29.85, -90, 180}, {30, 29.85, -90, 180},   {0.15, 7.5, 0, 180},    {0.15, 15, 0, 180},
      {0.15, 22.5, 0, 180},  {39.85, 7.5, 180, 180},  {39.85, 15, 180, 180},  {39.85, 22.5, 180, 180}};
  const Place& p = kPlaces[i];
  sim::SensorSpec s;
  s.name = "hall_" + std::to_string(i);
  s.topic = "/" + s.name + "/scan";
  s.pose = geometry::Pose2(p.x, p.y, geometry::degToRad(p.yaw_deg));
  s.fov_deg = p.fov_deg;
  s.resolution_deg = 0.5;
  s.rate_hz = 15.0;
  s.phase_s = (1.0 / 15.0) * i / of;  // spread over one period, as unsynchronised sensors are
  s.range_max_m = range_max_m;
  s.mount_height_m = 0.25;
  return s;
}

// People walk between random free points of the hall at 0.7-1.4 m/s and
// stand 1-5 s at a third of the way-points.
inline sim::Scenario makeHall(int sensors, int people, double duration_s, uint64_t seed, double range_max_m = 50.0) {
  sim::Scenario sc;
  sc.name = "bench_hall";
  sc.seed = seed;
  sc.rng_seed = sim::mixSeed(sim::mixSeed(seed, static_cast<uint64_t>(sensors)), static_cast<uint64_t>(people));
  sc.duration_s = duration_s;
  sc.gt_rate_hz = 15.0;
  sc.description = "benchmark hall";
  sc.world.name = "bench_hall";
  sc.world.walls.push_back({{0, 0}, {kWidthM, 0}, {kWidthM, kDepthM}, {0, kDepthM}, {0, 0}});
  for (int k = 0; k < 6; ++k) {
    sim::Obstacle pillar;
    pillar.name = "pillar_" + std::to_string(k);
    pillar.kind = sim::Obstacle::Kind::kCircle;
    pillar.center = {10.0 + 10.0 * (k % 3), k < 3 ? 10.0 : 20.0};
    pillar.radius_m = 0.25;
    pillar.height_m = 3.0;
    sc.world.obstacles.push_back(pillar);
  }
  for (int i = 0; i < sensors; ++i) sc.sensors.push_back(hallSensor(i, sensors, range_max_m));
  sim::Rng r(sim::mixSeed(sc.rng_seed, 0x7261));
  auto freePoint = [&]() {
    Vector2d p;
    do p = {r.uniform(1.0, kWidthM - 1.0), r.uniform(1.0, kDepthM - 1.0)};
    while (sc.world.clearance(p) < 0.6);
    return p;
  };
  for (int id = 1; id <= people; ++id) {
    sim::Person p;
    p.id = id;
    p.gait_phase0_rad = r.uniform(0.0, 2.0 * geometry::kPi);
    sim::PathBuilder b(freePoint(), 0.0);
    while (b.time() < duration_s) {
      Vector2d next = freePoint();
      // Pillars are thin: step around one by a way-point beside it.
      for (const auto& o : sc.world.obstacles) {
        const Vector2d a = b.position(), d = next - a;
        const double t = std::clamp((o.center - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        if ((a + t * d - o.center).norm() < 0.6) next = o.center + Vector2d(0.0, 1.0);
      }
      b.walkTo(next, r.uniform(0.7, 1.4));
      if (r.bernoulli(1.0 / 3.0)) b.stand(r.uniform(1.0, 5.0));
    }
    p.phases = b.build();
    sc.people.push_back(p);
  }
  return sc;
}

/// A field of /proc/self/status in kB (VmRSS, VmHWM), -1 when absent.
inline int64_t procStatusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.compare(0, k.size(), k) == 0) return std::stoll(line.substr(k.size()));
  return -1;
}

/// CPU time of the calling thread [s].
inline double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Pins the process to one CPU (cpu < 0: not at all); throws when it cannot.
inline void pinToCpu(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) throw std::runtime_error("cannot pin to CPU " + std::to_string(cpu));
}

}  // namespace laflector::bench
