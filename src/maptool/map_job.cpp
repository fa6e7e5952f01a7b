#include "maptool/map_job.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/error.h"
#include "common/progress.h"
#include "common/skip_counter.h"
#include "sensors/site_resolver.h"

namespace laflector::maptool {


MapJobResult runMapJob(const site::Site& site, const SourceFactory& open, const MapJobOptions& options) {
  if (site.sensors.empty()) throw ConfigError(site.source_path + ": the site has no sensors");
  const std::size_t n = site.sensors.size();
  MapJobResult res;
  res.sensors.resize(n);
  std::vector<mapping::BackgroundModel> models;
  for (std::size_t i = 0; i < n; ++i) {
    models.emplace_back(options.detector.background);
    res.sensors[i].name = site.sensors[i].name;
    res.sensors[i].in_map = site.sensors[i].pose.has_value() || n == 1;
  }

  // Pass 1: learn the background of every sensor over the whole recording.
  // Scans go to sensors by the rule every app shares (sensors/site_resolver.h:
  // a single-sensor site takes the recording's scan topic whatever it is called).
  SkipCounter skips("laflector-map");
  skips.setQuiet(options.quiet);
  std::unique_ptr<sensors::SiteResolver> resolver;
  {
    auto source = open();
    resolver = std::make_unique<sensors::SiteResolver>(site, *source, options.topics);
    if (!resolver->note().empty() && !options.quiet) std::cerr << "laflector-map: " << resolver->note() << "\n";
    sensors::Scan scan;
    Progress progress("learning background", 100, !options.quiet);
    while (source->next(scan)) {
      const int k = resolver->sensorFor(scan);
      if (k < 0) {
        skips.skip("topic not in the site", scan.topic);
        continue;
      }
      try {
        models[static_cast<std::size_t>(k)].update(scan);
      } catch (const InputError& e) {
        skips.skip("beam count changed", e.what());
        continue;
      }
      if (res.first_stamp_ns == 0 || scan.stamp_ns < res.first_stamp_ns) res.first_stamp_ns = scan.stamp_ns;
      res.last_stamp_ns = std::max(res.last_stamp_ns, scan.stamp_ns);
      ++res.sensors[static_cast<std::size_t>(k)].scans;
      if (source->progress() >= 0) progress.update(static_cast<int64_t>(100 * source->progress()));
    }
    progress.finish();
  }
  res.scans_skipped = skips.total();

  // The static map from every placed sensor's background.
  std::vector<mapping::SensorBackground> placed;
  for (std::size_t i = 0; i < n; ++i) {
    if (res.sensors[i].in_map && models[i].beams() > 0) placed.push_back({&models[i], site.sensors[i].poseOrIdentity()});
  }
  res.map = mapping::StaticMap::build(placed, options.map);
  auto map = std::make_shared<const mapping::StaticMap>(res.map);

  // Pass 2: moving points with the learnt (frozen) background and the map.
  {
    std::vector<detection::DetectionPipeline> pipes;
    detection::DetectorOptions det = options.detector;
    det.learn_online = false;
    for (std::size_t i = 0; i < n; ++i) {
      pipes.emplace_back(site.sensors[i].name, site.sensors[i].mount, det);
      if (models[i].beams() > 0) pipes.back().setBackground(models[i]);
      if (res.sensors[i].in_map && !map->empty()) pipes.back().setStaticMap(map, site.sensors[i].poseOrIdentity());
    }
    auto source = open();
    sensors::Scan scan;
    Progress progress("extracting moving points", 100, !options.quiet);
    while (source->next(scan)) {
      const int k = resolver->sensorFor(scan);
      if (k < 0) continue;
      auto& pipe = pipes[static_cast<std::size_t>(k)];
      if (pipe.background() && pipe.background()->beams() != scan.size()) continue;
      const auto dets = pipe.process(scan);
      SensorSummary& s = res.sensors[static_cast<std::size_t>(k)];
      s.detections += static_cast<int64_t>(dets.detections.size());
      s.moving_points += static_cast<int64_t>(pipe.movingPoints().size());
      if (!s.in_map) continue;
      const geometry::Pose2 T = site.sensors[static_cast<std::size_t>(k)].poseOrIdentity();
      for (const auto& p : pipe.movingPoints()) res.moving_points.push_back({scan.stamp_ns, k, T * p});
      if (source->progress() >= 0) progress.update(static_cast<int64_t>(100 * source->progress()));
    }
    progress.finish();
  }
  for (std::size_t i = 0; i < n; ++i) {
    res.sensors[i].beams = models[i].beams();
    res.sensors[i].learnt_fraction = models[i].learntFraction();
  }

  // Files.
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (!fs::is_directory(options.out_dir)) throw Error("cannot create output folder " + options.out_dir);
  const std::string dir = options.out_dir + "/";
  if (!res.map.empty()) {
    res.map.saveGridmap(dir + "map.gridmap.gz");
    res.map.saveRosMap(dir + "map.yaml", "map.png");
    res.written.insert(res.written.end(), {dir + "map.gridmap.gz", dir + "map.png", dir + "map.yaml"});
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (models[i].beams() == 0) continue;
    const std::string p = dir + "background_" + site.sensors[i].name + ".yaml";
    models[i].save(p);
    res.written.push_back(p);
  }
  {
    const std::string p = dir + "moving_points.csv";
    std::ofstream f(p);
    f << "# t_s, sensor, x_m, y_m (site frame)\n";
    f.precision(12);
    for (const auto& m : res.moving_points) {
      f << m.stamp_ns * 1e-9 << "," << site.sensors[static_cast<std::size_t>(m.sensor)].name << ","
        << static_cast<float>(m.p_site.x()) << "," << static_cast<float>(m.p_site.y()) << "\n";
    }
    if (!f) throw Error("cannot write " + p);
    res.written.push_back(p);
  }
  renderMovingPoints(site, res, dir + "moving_points.png", options.picture_max_px);
  res.written.push_back(dir + "moving_points.png");
  return res;
}

}  // namespace laflector::maptool
