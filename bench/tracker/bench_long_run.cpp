// Long-run benchmark of the offline tracker (issue 16): a simulated
// 16-LiDAR, 100-person site (bench_tracker's 40 x 30 m hall) for an hour,
// generated on the fly (never stored), through the whole offline job as
// laflector-tracker runs it (tracker_app::runOffline: the warm-up pass over
// the whole recording, the tracking pass, the fixed-lag smoother, the tracks
// CSV, the summary). Reports scans/s, peak RSS and the CPU time per recorded
// hour, with the simulator's own time measured apart.
//
//   build/bench/bench_long_run                       # 16 x 100, 60 min (~10 min of CPU)
//   build/bench/bench_long_run --minutes 5           # the same hall, 5 min of it
//   build/bench/bench_long_run --csv tracks.csv      # keep the CSV (default: /dev/null, still formatted)
//
// One core: pinned to --cpu (default 0; -1 = no pinning), the tracker runs
// single-threaded (--threads 1 unless given).
#include <sched.h>
#include <sys/resource.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench_hall.h"
#include "common/time.h"
#include "sim/simulate.h"
#include "tracker_app/offline.h"

namespace {

using namespace laflector;

double processCpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The scenario's scans in time order (ties: sensor index, as sim::simulate
// sorts them), each simulated when asked for. People's phases are cut to a
// window around the current time (their position lookup is linear in the
// phases), the gait carried over, so that an hour costs what a minute does.
class HallStream : public sensors::ScanSource {
 public:
  HallStream(const sim::Scenario& sc, double duration_s, double* sim_cpu_s)
      : full_(sc), duration_ns_(secondsToNs(duration_s)), sim_cpu_s_(sim_cpu_s) {
    next_k_.assign(sc.sensors.size(), 0);
    for (const auto& s : sc.sensors) topics_.push_back({s.topic, "sensor_msgs/LaserScan", 0});
  }

  bool next(sensors::Scan& out) override {
    const double c0 = bench::threadCpuS();
    std::size_t best = 0;
    int64_t best_ns = 0;
    for (std::size_t s = 0; s < full_.sensors.size(); ++s) {
      const int64_t t = tNs(s, next_k_[s]);
      if (s == 0 || t < best_ns) best = s, best_ns = t;
    }
    if (best_ns >= duration_ns_) return false;
    const double t_s = nsToSeconds(best_ns);
    if (t_s >= window_until_s_) cutWindow(t_s);
    const int64_t k = next_k_[best]++;
    out = sim::simulateScan(window_, best, t_s, sim::mixSeed(sim::mixSeed(full_.rng_seed, 1000 + best),
                                                              static_cast<uint64_t>(k)));
    out.seq = k;
    ++scans_;
    *sim_cpu_s_ += bench::threadCpuS() - c0;
    return true;
  }
  std::string describe() const override { return "simulated hall (on the fly)"; }
  std::vector<sensors::TopicInfo> topics() const override { return topics_; }
  double progress() const override {
    return static_cast<double>(std::min(last_ns(), duration_ns_)) / static_cast<double>(duration_ns_);
  }

 private:
  static constexpr double kWindowS = 30.0;
  int64_t tNs(std::size_t s, int64_t k) const {
    const auto& spec = full_.sensors[s];
    return secondsToNs(spec.phase_s) + k * static_cast<int64_t>(std::llround(1e9 / spec.rate_hz));
  }
  int64_t last_ns() const {
    int64_t t = 0;
    for (std::size_t s = 0; s < next_k_.size(); ++s) t = std::max(t, tNs(s, next_k_[s]));
    return t;
  }
  void cutWindow(double t_s) {
    window_ = full_;
    window_until_s_ = t_s + kWindowS;
    for (std::size_t i = 0; i < window_.people.size(); ++i) {
      const auto& all = full_.people[i].phases;
      auto& p = window_.people[i];
      // Keep one phase before the window (the heading blends from it).
      std::size_t first = 0;
      while (first + 1 < all.size() && all[first + 1].t1_s <= t_s) ++first;
      std::size_t last = first;
      while (last < all.size() && all[last].t0_s <= window_until_s_) ++last;
      double walked = 0.0;
      for (std::size_t k = 0; k < first; ++k)
        if (all[k].mode == sim::Phase::Mode::kWalk) walked += (all[k].p1 - all[k].p0).norm();
      p.phases.assign(all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(last));
      p.gait_phase0_rad = full_.people[i].gait_phase0_rad + 2.0 * geometry::kPi * walked / p.size.stride_m;
    }
  }

  const sim::Scenario& full_;
  sim::Scenario window_;
  double window_until_s_ = -1.0;
  int64_t duration_ns_;
  double* sim_cpu_s_;
  std::vector<int64_t> next_k_;
  std::vector<sensors::TopicInfo> topics_;
  int64_t scans_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int sensors = 16, people = 100, cpu = 0, threads = 1;
  double minutes = 60.0;
  uint64_t seed = 1;
  std::string csv = "/dev/null", summary;
  CLI::App app{"Offline tracker on an hour of a simulated 16-LiDAR, 100-person site, generated on the fly"};
  app.add_option("--sensors", sensors, "LiDARs (1..16)");
  app.add_option("--people", people, "people walking in the hall");
  app.add_option("--minutes", minutes, "recorded time simulated [min]");
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--cpu", cpu, "pin to this CPU (-1: no pinning)");
  app.add_option("--threads", threads, "laflector-tracker --threads");
  app.add_option("--csv", csv, "tracks CSV (default /dev/null: formatted, not kept)");
  app.add_option("--summary-json", summary, "the run's summary JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    if (sensors < 1 || sensors > 16 || people < 0 || !(minutes > 0))
      throw std::runtime_error("--sensors 1..16, --people >= 0, --minutes > 0");
    bench::pinToCpu(cpu);
    const double duration_s = minutes * 60.0;
    const sim::Scenario sc = bench::makeHall(sensors, people, duration_s, seed);
    const site::Site site = sim::makeSite(sc);
    tracker_app::OfflineOptions o;
    o.tracks_csv = csv;
    o.summary_json = summary;
    o.keep_track_rows = false;
    o.progress = false;
    o.quiet = true;
    double sim_cpu_s = 0;
    const double cpu0 = processCpuS();
    const auto wall0 = std::chrono::steady_clock::now();
    const tracker_app::OfflineResult r =
        tracker_app::runOffline(site, [&] { return std::make_unique<HallStream>(sc, duration_s, &sim_cpu_s); }, o);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu_s = processCpuS() - cpu0;
    const double tracker_cpu_s = cpu_s - sim_cpu_s;
    const double per_hour = 3600.0 / duration_s;
    const double peak_mb = static_cast<double>(bench::procStatusKb("VmHWM")) / 1024.0;
    std::string l1, l5, l15;
    std::ifstream("/proc/loadavg") >> l1 >> l5 >> l15;
    std::printf("| sensors | people | recorded | scans | rows | tracks | scans/s (CPU, tracker) | CPU per recorded hour "
                "(tracker / + simulator) | wall | peak RSS |\n|---|---|---|---|---|---|---|---|---|---|\n");
    std::printf("| %d | %d | %.0f min | %lld | %lld | %lld | %.0f | %.0f s / %.0f s | %.0f s | %.0f MB |\n", sensors,
                people, minutes, static_cast<long long>(r.scans), static_cast<long long>(r.rows),
                static_cast<long long>(r.unique_tracks), tracker_cpu_s > 0 ? r.scans / tracker_cpu_s : 0.0,
                tracker_cpu_s * per_hour, cpu_s * per_hour, wall_s, peak_mb);
    std::printf("\nsimulator %.1f s CPU (both passes), tracker %.1f s CPU; max %lld tracks at once; load average at the "
                "end: %s %s %s\n",
                sim_cpu_s, tracker_cpu_s, static_cast<long long>(r.max_concurrent), l1.c_str(), l5.c_str(), l15.c_str());
    std::printf("smoother: at most %lld updates held; its scan history (hidden-row check): at most %lld scans, %.1f MB\n",
                static_cast<long long>(r.smoother_max_held), static_cast<long long>(r.history_max_scans),
                static_cast<double>(r.history_max_bytes) / (1024.0 * 1024.0));
  } catch (const std::exception& e) {
    std::cerr << "bench_long_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
