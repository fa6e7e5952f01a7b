// Ego-motion and localization on the simulated robot (laflector-sim
// --scenario robot, runs 1-5): platform pose error against the truth and
// CPU time per scan (median, p99), for every way the pose can be had.
//   build/bench/bench_platform [--runs 1-5] [--duration S]
// On a real recording (no truth): scan matching alone, its trusted matches,
// goodness, poor share and CPU time per scan; --range-image PNG draws the
// scans as beam x time (range as grey, the first 1200 scans from --from).
//   build/bench/bench_platform --recording BAG --topic T [--range-image PNG [--from SCAN]]
// CPU time is the thread's (CLOCK_THREAD_CPUTIME_ID), so a loaded machine
// stretches wall time but hardly these figures.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "platform/map_localizer.h"
#include "sensors/scan_source.h"
#include "platform/platform_poses.h"
#include "platform/pose_eval.h"
#include "sim/simulate.h"

namespace {

using namespace laflector;

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct Variant {
  std::string name;
  bool odometry;  ///< uses the wheel odometry
  std::function<std::unique_ptr<platform::PoseProvider>(const sim::SimOutput&, const mapping::StaticMap&,
                                                          std::unique_ptr<platform::OdometryPoseProvider>)>
      make;
};

/// The scan matcher's options every variant uses (--scan-matching KEY=VALUE changes one).
platform::ScanMatchingOptions g_sm;

void setScanMatchingOption(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw std::runtime_error("--scan-matching wants KEY=VALUE, not '" + kv + "'");
  const std::string k = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  if (k == "map_cell_m") g_sm.map_cell_m = v;
  else if (k == "map_min_hits") g_sm.map_min_hits = static_cast<int>(v);
  else if (k == "map_keep_radius_m") g_sm.map_keep_radius_m = v;
  else if (k == "local_map_keyframes") g_sm.local_map_keyframes = static_cast<int>(v);
  else if (k == "keyframe_distance_m") g_sm.keyframe_distance_m = v;
  else if (k == "keyframe_angle_deg") g_sm.keyframe_angle_deg = v;
  else if (k == "point_spacing_m") g_sm.point_spacing_m = v;
  else if (k == "min_goodness") g_sm.min_goodness = v;
  else if (k == "icp_smallest_threshold_m") g_sm.icp_smallest_threshold_m = v;
  else throw std::runtime_error("--scan-matching: unknown option '" + k + "'");
}

/// Scan matching alone over a real recording's scans of `topic`.
int benchRecording(const std::string& path, const std::string& topic, const std::string& range_image, int from) {
  sensors::SourceOptions so;
  so.topics = {topic};
  so.quiet = true;
  const std::vector<sensors::Scan> scans = sensors::readAllScans(path, so);
  if (scans.empty()) {
    std::fprintf(stderr, "bench_platform: no scans of %s in %s\n", topic.c_str(), path.c_str());
    return 1;
  }
  platform::ScanMatchingPoseProvider p(g_sm, std::nullopt, nullptr);
  std::vector<double> cpu, good;
  int64_t poor = 0, returns = 0;
  for (const auto& sc : scans) {
    const double c0 = cpuMs();
    p.addScan(0, sc, geometry::Pose2());
    const platform::PlatformPose pose = p.poseAt(sc.stamp_ns);
    cpu.push_back(cpuMs() - c0);
    poor += pose.status == platform::PoseStatus::kPoor;
    for (std::size_t i = 0; i < sc.size(); ++i) returns += sc.isReturn(i);
  }
  for (const auto& r : p.records()) good.push_back(r.goodness);
  std::printf("| recording | scans | returns per scan | trusted matches | goodness median / p90 | poor | CPU ms/scan median | p99 |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::printf("| %s | %zu | %.1f | %lld | %.2f / %.2f | %.1f %% | %.2f | %.2f |\n", path.substr(path.rfind('/') + 1).c_str(),
              scans.size(), static_cast<double>(returns) / static_cast<double>(scans.size()),
              static_cast<long long>(p.matched()), quantile(good, 0.5), quantile(good, 0.9),
              100.0 * static_cast<double>(poor) / static_cast<double>(scans.size()), quantile(cpu, 0.5),
              quantile(cpu, 0.99));
  if (!range_image.empty()) {
    const int beams = static_cast<int>(scans.front().size()), n = 1200;
    cv::Mat img(beams, n, CV_8UC1, cv::Scalar(255));
    for (int k = 0; k < n && from + k < static_cast<int>(scans.size()); ++k) {
      const auto& sc = scans[static_cast<std::size_t>(from + k)];
      for (int i = 0; i < beams && i < static_cast<int>(sc.size()); ++i)
        if (sc.isReturn(static_cast<std::size_t>(i)))
          img.at<uint8_t>(beams - 1 - i, k) = static_cast<uint8_t>(
              std::min(230.0, 230.0 * sc.ranges_m[static_cast<std::size_t>(i)] / std::max(0.1f, sc.range_max_m)));
    }
    if (!cv::imwrite(range_image, img)) {
      std::fprintf(stderr, "bench_platform: cannot write %s\n", range_image.c_str());
      return 1;
    }
  }
  return 0;
}

int benchMain(int argc, char** argv) {
  int run0 = 1, run1 = 5, from = 0;
  double duration = 0;
  std::string recording, topic, range_image, only;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--runs") && has) std::sscanf(argv[++i], "%d-%d", &run0, &run1);
    else if (!std::strcmp(argv[i], "--duration") && has) duration = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--recording") && has) recording = argv[++i];
    else if (!std::strcmp(argv[i], "--topic") && has) topic = argv[++i];
    else if (!std::strcmp(argv[i], "--range-image") && has) range_image = argv[++i];
    else if (!std::strcmp(argv[i], "--from") && has) from = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--scan-matching") && has) setScanMatchingOption(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && has) only = argv[++i];
    else {
      std::fprintf(stderr, "bench_platform: unknown or incomplete argument '%s' (--runs A-B, --duration S, --recording BAG --topic T [--range-image PNG [--from SCAN]], --scan-matching KEY=VALUE, --only VARIANT-SUBSTRING)\n", argv[i]);
      return 2;
    }
  }
  if (!recording.empty()) return benchRecording(recording, topic, range_image, std::max(0, from));
  const std::vector<Variant> variants = {
      {"odometry (interpolated)", true,
       [](const sim::SimOutput&, const mapping::StaticMap&, std::unique_ptr<platform::OdometryPoseProvider> o)
           -> std::unique_ptr<platform::PoseProvider> { return o; }},
      {"scan matching + odometry prior", true,
       [](const sim::SimOutput& s, const mapping::StaticMap&, std::unique_ptr<platform::OdometryPoseProvider> o)
           -> std::unique_ptr<platform::PoseProvider> {
         return std::make_unique<platform::ScanMatchingPoseProvider>(g_sm,
                                                                     s.scenario.platform.poseAt(0), std::move(o));
       }},
      {"scan matching alone", false,
       [](const sim::SimOutput& s, const mapping::StaticMap&, std::unique_ptr<platform::OdometryPoseProvider>)
           -> std::unique_ptr<platform::PoseProvider> {
         return std::make_unique<platform::ScanMatchingPoseProvider>(g_sm,
                                                                     s.scenario.platform.poseAt(0), nullptr);
       }},
      {"map + odometry", true,
       [](const sim::SimOutput& s, const mapping::StaticMap& m, std::unique_ptr<platform::OdometryPoseProvider> o)
           -> std::unique_ptr<platform::PoseProvider> {
         return std::make_unique<platform::MapLocalizationProvider>(m, platform::MapLocalizationOptions{},
                                                                    s.scenario.platform.poseAt(0), std::move(o));
       }},
      {"map, unknown start, no odometry", false,
       [](const sim::SimOutput& s, const mapping::StaticMap& m, std::unique_ptr<platform::OdometryPoseProvider>)
           -> std::unique_ptr<platform::PoseProvider> {
         return std::make_unique<platform::MapLocalizationProvider>(
             m, platform::MapLocalizationOptions{}, std::nullopt,
             std::make_unique<platform::ScanMatchingPoseProvider>(g_sm,
                                                                  s.scenario.platform.poseAt(0), nullptr));
       }},
  };
  std::printf("| run | pose from | scans | median m | median deg | p95 m | max m | CPU ms/scan median | p99 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int run = run0; run <= run1; ++run) {
    const sim::Scenario sc = sim::makeScenario("robot", run);
    sim::SimOptions so;
    so.duration_s = duration;
    const sim::SimOutput out = sim::simulate(sc, so);
    const mapping::StaticMap map = sim::worldMap(sc);
    std::vector<platform::StampedPose> truth;
    for (const auto& t : out.platform_truth) truth.push_back({static_cast<double>(t.stamp_ns) * 1e-9, t.pose});
    std::vector<geometry::Pose2> mounts;
    for (const auto& s : out.site.sensors) mounts.push_back(s.poseOrIdentity());
    for (const auto& v : variants) {
      if (!only.empty() && v.name.find(only) == std::string::npos) continue;
      auto odo = std::make_unique<platform::OdometryPoseProvider>(platform::OdometryInterpolationOptions{},
                                                                  sc.platform.poseAt(0), "sim odometry");
      for (const auto& o : out.odometry) {
        sensors::OdometrySample s;
        s.stamp_ns = s.header_stamp_ns = o.stamp_ns;
        s.T_odom_base = o.T_odom_base;
        s.vx_mps = o.vx_mps;
        s.wz_radps = o.wz_radps;
        odo->addOdometry(s);
      }
      platform::PlatformPoser poser(mounts, v.make(out, map, std::move(odo)));
      std::vector<platform::StampedPose> est;
      std::vector<double> cpu;
      for (const auto& scan : out.scans) {
        const int s = [&] {
          for (std::size_t i = 0; i < out.site.sensors.size(); ++i)
            if (out.site.sensors[i].name == scan.sensor) return static_cast<int>(i);
          return -1;
        }();
        const double c0 = cpuMs();
        const auto T = poser.place(s, scan);
        cpu.push_back(cpuMs() - c0);
        if (T) est.push_back({static_cast<double>(scan.stamp_ns) * 1e-9, poser.last().T_site_platform});
      }
      const platform::PoseErrors e = platform::poseErrors(est, truth);
      std::printf("| %d | %s | %d/%zu | %.3f | %.2f | %.3f | %.3f | %.2f | %.2f |\n", run, v.name.c_str(), e.compared,
                  out.scans.size(), e.median_m, e.median_deg, e.p95_m, e.max_m, quantile(cpu, 0.5),
                  quantile(cpu, 0.99));
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return benchMain(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_platform: %s\n", e.what());
    return 1;
  }
}
