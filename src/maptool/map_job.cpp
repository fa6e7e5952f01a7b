#include "maptool/map_job.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/error.h"
#include "common/progress.h"
#include "common/skip_counter.h"
#include "common/time.h"
#include "sensors/site_resolver.h"

namespace laflector::maptool {

std::size_t quietestWindow(const std::vector<int64_t>& counts, std::size_t window_bins) {
  if (window_bins == 0 || counts.size() <= window_bins) return 0;
  int64_t sum = 0;
  for (std::size_t b = 0; b < window_bins; ++b) sum += counts[b];
  int64_t best = sum;
  std::size_t best_start = 0;
  for (std::size_t start = 1; start + window_bins <= counts.size(); ++start) {
    sum += counts[start + window_bins - 1] - counts[start - 1];
    if (sum < best) {
      best = sum;
      best_start = start;
    }
  }
  return best_start;
}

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
  res.learnt_from_ns = res.first_stamp_ns;
  res.learnt_to_ns = res.last_stamp_ns;
  if (options.quietest_s < 0 || !std::isfinite(options.quietest_s))
    throw ConfigError("--quietest must be a number of seconds >= 0");
  if (options.reference && !(options.reference_min_fraction > 0 && options.reference_min_fraction <= 1))
    throw ConfigError("reference_min_fraction must be in (0, 1]");

  // The quietest stretch: foreground returns per second against the whole
  // recording's background, then the backgrounds learnt again from that
  // stretch alone.
  const int64_t window_ns = secondsToNs(options.quietest_s);
  if (options.quietest_s > 0 && res.last_stamp_ns - res.first_stamp_ns > window_ns) {
    std::vector<int64_t> counts(static_cast<std::size_t>((res.last_stamp_ns - res.first_stamp_ns) / kNsPerS) + 1, 0);
    {
      auto source = open();
      sensors::Scan scan;
      std::vector<mapping::BeamState> states;
      while (source->next(scan)) {
        const int k = resolver->sensorFor(scan);
        if (k < 0 || models[static_cast<std::size_t>(k)].beams() != scan.size()) continue;
        if (scan.stamp_ns < res.first_stamp_ns || scan.stamp_ns > res.last_stamp_ns) continue;
        models[static_cast<std::size_t>(k)].classify(scan, states);
        int64_t fg = 0;
        for (auto st : states) fg += st == mapping::BeamState::kForeground;
        counts[static_cast<std::size_t>((scan.stamp_ns - res.first_stamp_ns) / kNsPerS)] += fg;
      }
    }
    const auto bins = static_cast<std::size_t>(std::ceil(options.quietest_s - 1e-9));
    const std::size_t start = quietestWindow(counts, bins);
    res.learnt_from_ns = res.first_stamp_ns + static_cast<int64_t>(start) * kNsPerS;
    res.learnt_to_ns = std::min(res.last_stamp_ns, res.learnt_from_ns + window_ns);
    res.quietest_foreground = 0;
    for (std::size_t b = start; b < std::min(counts.size(), start + bins); ++b) res.quietest_foreground += counts[b];
    for (auto& m : models) m = mapping::BackgroundModel(options.detector.background);
    for (auto& s : res.sensors) s.scans = 0;
    auto source = open();
    sensors::Scan scan;
    while (source->next(scan)) {
      const int k = resolver->sensorFor(scan);
      if (k < 0 || scan.stamp_ns < res.learnt_from_ns || scan.stamp_ns > res.learnt_to_ns) continue;
      try {
        models[static_cast<std::size_t>(k)].update(scan);
      } catch (const InputError&) {
        continue;  // counted in the first pass
      }
      ++res.sensors[static_cast<std::size_t>(k)].scans;
    }
  }
  if (options.reference)
    for (auto& m : models) m.promoteSteady(options.reference_min_fraction);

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
  if (options.reference) {
    const std::string site_path = options.site_out.empty() ? site.source_path : options.site_out;
    if (site_path.empty()) return res;  // a site parsed from text (tests): nothing to write
    site::Site with = site;
    const fs::path site_dir = fs::absolute(fs::path(site_path)).lexically_normal().parent_path();
    with.reference = fs::absolute(fs::path(options.out_dir)).lexically_normal().lexically_relative(site_dir).string();
    if (with.reference.empty()) with.reference = fs::absolute(fs::path(options.out_dir)).string();
    site::saveSite(with, site_path);
    res.site_written = site_path;
    res.written.push_back(site_path);
  }
  return res;
}

}  // namespace laflector::maptool
