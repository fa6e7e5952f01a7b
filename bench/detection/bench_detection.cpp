// Extraction throughput of the per-sensor pipeline (background classification
// and learning, clustering, heuristic classification) in scans per second on
// one core, for 512-, 768- and 1440-beam scans of a room with three people
// walking (BM_Pipeline, BM_PipelineFrozenBackground) and for real 768-beam
// recordings of ../shared/data learning online (BM_PipelineRecording, skipped
// without them); and the per-scan time of every person detector
// (BM_Detector/<name>).
// Run: taskset -c 1 build/bin/bench_detection --benchmark_filter=BM_Pipeline.*768
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "detection/detection_pipeline.h"
#include "detection/synthetic_scene.h"
#include "sensors/scan_source.h"
#include "testing/test_util.h"

namespace {

using namespace laflector;

struct Setup {
  std::vector<sensors::Scan> scans;  // with people, cycled through
  detection::DetectionPipeline pipe{"bench", site::MountHeight::kLeg};
};

/// `n` scans of `room` with three people walking, stamps after `t`.
std::vector<sensors::Scan> peopleScans(const detection::SyntheticScene& room, const detection::SyntheticLidar& lidar,
                                       std::mt19937& rng, int64_t& t, int n) {
  std::vector<sensors::Scan> out;
  for (int k = 0; k < n; ++k) {
    detection::SyntheticScene scene = room;
    const double a = k * 0.05;
    scene.addLegs({2.0 + 1.5 * std::cos(a), 1.5 * std::sin(a)}, a + 1.57);
    scene.addLegs({5.0, -3.0 + 0.03 * k}, 1.57);
    scene.addLegs({6.5 - 0.02 * k, 1.0}, 3.14);
    out.push_back(renderScan(scene, lidar, t += 100'000'000, rng));
  }
  return out;
}

Setup make(int beams, double fov_rad, bool learn_online) {
  detection::SyntheticScene room = detection::SyntheticScene::room(-2, -5, 9, 5);
  room.circles.push_back({{4.0, 2.0}, 0.3});
  detection::SyntheticLidar lidar = detection::SyntheticLidar::make(beams, fov_rad, 15.0);
  std::mt19937 rng(5);
  detection::DetectorOptions o;
  o.learn_online = learn_online;
  Setup s{{}, detection::DetectionPipeline("bench", site::MountHeight::kLeg, o)};
  int64_t t = 0;
  for (int k = 0; k < 100; ++k) s.pipe.background()->update(renderScan(room, lidar, t += 100'000'000, rng));
  s.scans = peopleScans(room, lidar, rng, t, 200);
  return s;
}

void runBench(benchmark::State& state, double fov_rad, bool learn_online) {
  Setup s = make(static_cast<int>(state.range(0)), fov_rad, learn_online);
  std::size_t k = 0, detections = 0;
  int64_t stamp = s.scans.back().stamp_ns;
  for (auto _ : state) {
    sensors::Scan& scan = s.scans[k++ % s.scans.size()];
    scan.stamp_ns = stamp += 100'000'000;
    const auto d = s.pipe.process(scan);
    detections += d.detections.size();
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations());  // items = scans
  state.counters["detections_per_scan"] =
      benchmark::Counter(static_cast<double>(detections) / std::max<int64_t>(1, state.iterations()));
}

void BM_Pipeline(benchmark::State& state) {
  // 512 beams over 180 deg (RPLidar-like), 768 over 270 deg, 1440 over 360 deg.
  const int beams = static_cast<int>(state.range(0));
  const double fov = beams == 512 ? 3.14159 : beams == 768 ? 4.712 : 6.2788;
  runBench(state, fov, true);
}
void BM_PipelineFrozenBackground(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const double fov = beams == 512 ? 3.14159 : beams == 768 ? 4.712 : 6.2788;
  runBench(state, fov, false);
}
BENCHMARK(BM_Pipeline)->Arg(512)->Arg(768)->Arg(1440)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PipelineFrozenBackground)->Arg(512)->Arg(768)->Arg(1440)->Unit(benchmark::kMicrosecond);

/// A real recording (768 beams, 270 deg, 7.5 Hz, people walking), learning
/// online from its first scan as laflector-tracker does, cycled with stamps
/// that keep increasing (the model sees one long recording).
void BM_PipelineRecording(benchmark::State& state, const std::string& file) {
  const std::string path = testing::dataFile(file);
  if (path.empty()) {
    state.SkipWithError(("recording not found: ../shared/data/" + file).c_str());
    return;
  }
  sensors::SourceOptions so;
  so.quiet = true;
  std::vector<sensors::Scan> scans = sensors::readAllScans(path, so);
  if (scans.empty()) {
    state.SkipWithError("no scans");
    return;
  }
  detection::DetectionPipeline pipe("bench", site::MountHeight::kLeg, {});
  const int64_t period = scans.back().stamp_ns - scans.front().stamp_ns + 133'000'000;
  int64_t offset = 0;
  std::size_t k = 0, detections = 0;
  for (auto _ : state) {
    if (k == scans.size()) {
      k = 0;
      offset += period;
    }
    sensors::Scan& scan = scans[k++];
    const int64_t stamp = scan.stamp_ns;
    scan.stamp_ns += offset;
    const auto d = pipe.process(scan);
    scan.stamp_ns = stamp;
    detections += d.detections.size();
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["beams"] = static_cast<double>(scans.front().size());
  state.counters["detections_per_scan"] =
      benchmark::Counter(static_cast<double>(detections) / std::max<int64_t>(1, state.iterations()));
}

/// Per-scan detection time of each person detector (makePersonDetector names,
/// so a newly registered detector is measured too) on 541-beam 270 deg scans
/// (the two-laser recording's sensor), three people in the room: without a
/// background (every return clustered and classified, a moving platform) and
/// with a frozen one. The whole front end is timed, as a user gets it.
void BM_Detector(benchmark::State& state, const std::string& name, bool background) {
  detection::SyntheticScene room = detection::SyntheticScene::room(-2, -5, 9, 5);
  room.circles.push_back({{4.0, 2.0}, 0.3});
  detection::SyntheticLidar lidar = detection::SyntheticLidar::make(541, 4.712, 15.0);
  std::mt19937 rng(5);
  detection::DetectorOptions o;
  o.detector = name;
  o.use_background = background;
  o.learn_online = false;
  detection::DetectionPipeline pipe("bench", site::MountHeight::kLeg, o);
  int64_t t = 0;
  if (background)
    for (int k = 0; k < 100; ++k) pipe.background()->update(renderScan(room, lidar, t += 100'000'000, rng));
  const std::vector<sensors::Scan> scans = peopleScans(room, lidar, rng, t, 100);
  std::size_t k = 0, detections = 0;
  for (auto _ : state) {
    const auto d = pipe.process(scans[k++ % scans.size()]);
    detections += d.detections.size();
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["detections_per_scan"] =
      benchmark::Counter(static_cast<double>(detections) / std::max<int64_t>(1, state.iterations()));
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* file : {"ros1/stationary_populated_1.bag", "ros1/stationary_populated_3.bag"})
    benchmark::RegisterBenchmark((std::string("BM_PipelineRecording/") + file + "/768").c_str(),
                                 [file](benchmark::State& st) { BM_PipelineRecording(st, file); })
        ->Unit(benchmark::kMicrosecond);
  for (const std::string& name : detection::personDetectorNames())
    for (bool background : {false, true})
      benchmark::RegisterBenchmark(("BM_Detector/" + name + (background ? "/background" : "/no_background")).c_str(),
                                   [name, background](benchmark::State& st) { BM_Detector(st, name, background); })
          ->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
