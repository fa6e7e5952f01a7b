// Tracker benchmark: scans/s, per-update latency (median, p99) and memory of
// the whole laflector-tracker pipeline (detection with online background,
// site frame, tracker with scan-based occlusion reasoning, TRACKS encoding)
// on ONE core, for 1/4/16 sensors x 1/10/50/200 people in a simulated
// 40 x 30 m hall (deterministic seeds), Kalman and particle filter.
//
//   build/bench/bench_tracker                  # the README table (~2-3 min)
//   build/bench/bench_tracker --sensors 16 --people 200 --model particle
//
// Latency is the wall time of TrackerPipeline::addScan() with a zero reorder
// window, i.e. from a scan arriving to its tracks encoded as tracks_t: pure
// compute, without the live reorder window's deliberate wait (0.1 s).
#include <malloc.h>
#include <sched.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_hall.h"
#include "sim/rng.h"
#include "sim/simulate.h"
#include "tracker_app/offline.h"
#include "tracker_app/track_output.h"

namespace {

using namespace laflector;
using Eigen::Vector2d;

double g_range_max_m = 50.0;  // --range: every wall of the hall in range by default

int64_t g_process_peak_kb = 0;
bool g_digest = false;  // --digest (costs time inside the measured update)
bool g_no_evidence = false;  // --no-evidence: without the site's evidence grid (its cost)

// Resets VmHWM to the current RSS (Linux >= 4.0), so each configuration's peak
// is its own; the process peak is kept aside.
bool resetPeakRss() {
  g_process_peak_kb = std::max(g_process_peak_kb, bench::procStatusKb("VmHWM"));
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  // Nearest rank.
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t i = static_cast<std::size_t>(std::clamp(rank - 1.0, 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

struct Row {
  int sensors = 0, people = 0;
  bool particle = false;
  int64_t scans = 0;
  double scans_per_s = 0;            ///< per second of CPU time
  double median_ms = 0, p99_ms = 0, max_ms = 0;  ///< wall time per update
  double p99_cpu_ms = 0;             ///< CPU time per update (immune to preemption by other processes)
  double core_load = 0;              ///< CPU time / scene time: < 1 keeps up live
  double wall_over_cpu = 0;          ///< > 1: the machine was busy with other work
  double mean_tracks = 0;
  int64_t rss_base_kb = 0, peak_growth_kb = 0, end_growth_kb = 0;
  int64_t heap_kb = 0;       ///< heap in use by the pipeline at the end (its steady state)
  int64_t peak_rss_kb = 0;   ///< VmHWM of the process that ran it (simulated scans included)
  uint64_t digest = 0;
};

Row runOne(int sensors, int people, bool particle, double duration_s, double lead_in_s, uint64_t seed) {
  const sim::Scenario sc = bench::makeHall(sensors, people, duration_s, seed, g_range_max_m);
  sim::SimOptions so;
  so.lead_in_s = lead_in_s;
  sim::SimOutput sim_out = sim::simulate(sc, so);
  const int64_t measure_from_ns = sc.epoch_ns + static_cast<int64_t>(lead_in_s * 1e9);

  Row row;
  row.sensors = sensors;
  row.people = people;
  row.particle = particle;
  row.rss_base_kb = bench::procStatusKb("VmRSS");
  const auto heap_base_kb = static_cast<int64_t>(mallinfo2().uordblks / 1024);
  resetPeakRss();
  {
    tracker_app::OfflineOptions oo;
    oo.model = particle ? "particle" : "kalman";
    oo.reorder_window_s = 0.0;
    tracker_app::PipelineOptions popt = tracker_app::loadPipelineOptions(oo);
    if (g_no_evidence) popt.detector.evidence.enabled = false;
    tracker_app::TrackerPipeline pipe(sim_out.site, popt);
    int64_t confirmed_sum = 0, confirmed_n = 0;
    bool measuring = false;
    uint64_t digest = 1469598103934665603ULL;  // FNV-1a of every tracks_t: same figure = same output
    pipe.on_update = [&](const tracker_app::UpdateEvent& ev) {
      const std::vector<uint8_t> msg = tracker_app::encodeTracks(ev.stamp_ns, ev.update_seq, *ev.tracks, pipe.site());
      if (g_digest)
        for (uint8_t b : msg) digest = (digest ^ b) * 1099511628211ULL;
      if (!measuring) return;
      for (const auto& t : *ev.tracks) confirmed_sum += t.state == tracking::TrackState::kConfirmed;
      ++confirmed_n;
    };
    std::vector<double> lat_ms, cpu_ms;
    double busy_s = 0, cpu_s = 0;
    for (const sensors::Scan& scan : sim_out.scans) {
      const int s = pipe.sensorFor(scan);
      measuring = scan.stamp_ns >= measure_from_ns;
      const double c0 = bench::threadCpuS();
      const auto t0 = std::chrono::steady_clock::now();
      pipe.addScan(s, scan);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double dc = bench::threadCpuS() - c0;
      if (!measuring) continue;
      lat_ms.push_back(dt * 1e3);
      cpu_ms.push_back(dc * 1e3);
      busy_s += dt;
      cpu_s += dc;
    }
    pipe.flush();
    row.scans = static_cast<int64_t>(lat_ms.size());
    row.scans_per_s = cpu_s > 0 ? row.scans / cpu_s : 0;
    row.median_ms = percentile(lat_ms, 0.5);
    row.p99_ms = percentile(lat_ms, 0.99);
    row.p99_cpu_ms = percentile(cpu_ms, 0.99);
    row.max_ms = lat_ms.empty() ? 0 : *std::max_element(lat_ms.begin(), lat_ms.end());
    row.core_load = cpu_s / duration_s;
    row.wall_over_cpu = cpu_s > 0 ? busy_s / cpu_s : 0;
    row.mean_tracks = confirmed_n ? static_cast<double>(confirmed_sum) / confirmed_n : 0;
    row.end_growth_kb = bench::procStatusKb("VmRSS") - row.rss_base_kb;
    row.heap_kb = static_cast<int64_t>(mallinfo2().uordblks / 1024) - heap_base_kb;
    row.digest = digest;
  }
  row.peak_growth_kb = bench::procStatusKb("VmHWM") - row.rss_base_kb;
  return row;
}

// Runs one configuration in a child process, so that its memory figures are
// its own (no allocator reuse from an earlier configuration). Row is plain
// data: it crosses the pipe as bytes.
Row runForked(int sensors, int people, bool particle, double duration_s, double lead_in_s, uint64_t seed) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::cout << std::flush;
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    int code = 0;
    try {
      Row r = runOne(sensors, people, particle, duration_s, lead_in_s, seed);
      r.peak_rss_kb = std::max(g_process_peak_kb, bench::procStatusKb("VmHWM"));
      if (write(fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) code = 2;
    } catch (const std::exception& e) {
      std::cerr << "bench_tracker: " << e.what() << "\n";
      code = 1;
    }
    close(fd[1]);
    _exit(code);
  }
  close(fd[1]);
  Row r;
  const bool ok = read(fd[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("configuration " + std::to_string(sensors) + "x" + std::to_string(people) + " failed");
  return r;
}

std::vector<int> parseList(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) v.push_back(std::stoi(x));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sensors_list = "1,4,16", people_list = "1,10,50,200", model = "kalman";
  std::string pf_configs = "4x10,4x50,16x50,16x200";
  double duration_s = 10.0, lead_in_s = 4.0;
  uint64_t seed = 1;
  int cpu = 0;
  CLI::App app{"Tracker pipeline benchmark on one core (simulated hall, deterministic)"};
  app.add_option("--sensors", sensors_list, "sensor counts, comma-separated (1..16)");
  app.add_option("--people", people_list, "people counts, comma-separated");
  app.add_option("--model", model, "kalman or particle for the matrix");
  app.add_option("--pf", pf_configs, "SxP configurations also run with the particle filter ('' = none)");
  app.add_option("--duration", duration_s, "measured scene time per configuration [s]");
  app.add_option("--lead-in", lead_in_s, "empty hall first (background learning, not measured) [s]");
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--range", g_range_max_m, "sensors' range_max [m] (below ~45 m far walls and corners lie at the range limit)");
  app.add_option("--cpu", cpu, "pin to this CPU (-1: no pinning)");
  app.add_flag("--no-evidence", g_no_evidence, "without the site's evidence grid (to measure its cost)");
  app.add_flag("--digest", g_digest, "print a digest of every configuration's TRACKS output (to check that an "
               "optimisation changes no result; slows the timed updates)");
  CLI11_PARSE(app, argc, argv);
  try {
    bench::pinToCpu(cpu);
    if (model != "kalman" && model != "particle") throw std::runtime_error("--model must be kalman or particle");
    struct Run {
      int sensors, people;
      bool particle;
    };
    std::vector<Run> runs;
    for (int s : parseList(sensors_list))
      for (int p : parseList(people_list)) runs.push_back({s, p, model == "particle"});
    std::stringstream pf(pf_configs);
    std::string c;
    while (std::getline(pf, c, ','))
      if (const auto x = c.find('x'); x != std::string::npos)
        runs.push_back({std::stoi(c.substr(0, x)), std::stoi(c.substr(x + 1)), true});
    std::cout << "| sensors | people | model | scans | scans/s (CPU) | median ms | p99 ms | p99 ms (CPU) | max ms"
                 " | core load | mean confirmed tracks | peak RSS MB | pipeline peak / heap MB |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    double worst_wall_over_cpu = 0;
    for (const Run& run : runs) {
      if (run.sensors < 1 || run.sensors > 16 || run.people < 0)
        throw std::runtime_error("sensors must be 1..16 and people >= 0");
      const Row r = runForked(run.sensors, run.people, run.particle, duration_s, lead_in_s, seed);
      char line[512];
      std::snprintf(line, sizeof line,
                    "| %d | %d | %s | %lld | %.0f | %.3f | %.3f | %.3f | %.2f | %.3f | %.1f | %.0f | %.1f / %.1f |\n",
                    r.sensors, r.people, r.particle ? "particle" : "kalman", static_cast<long long>(r.scans),
                    r.scans_per_s, r.median_ms, r.p99_ms, r.p99_cpu_ms, r.max_ms, r.core_load, r.mean_tracks,
                    r.peak_rss_kb / 1024.0, r.peak_growth_kb / 1024.0, r.heap_kb / 1024.0);
      std::cout << line << std::flush;
      worst_wall_over_cpu = std::max(worst_wall_over_cpu, r.wall_over_cpu);
      if (g_digest)
        std::fprintf(stderr, "bench_tracker: %dx%d %s output digest %016llx\n", r.sensors, r.people,
                   r.particle ? "particle" : "kalman", static_cast<unsigned long long>(r.digest));
    }
    std::string l1, l5, l15;
    std::ifstream("/proc/loadavg") >> l1 >> l5 >> l15;
    const std::string load = l1 + " " + l5 + " " + l15;
    std::cout << "\nwall/CPU time of the updates: at most " << worst_wall_over_cpu
              << " (1 = the core was ours alone); load average at the end: " << load << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bench_tracker: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
