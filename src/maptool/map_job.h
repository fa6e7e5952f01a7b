#pragma once
/// @file laflector-map's whole job: learn every sensor's background from a
/// recording, build the site's static map, extract the recording's moving
/// points, and write the map files, the background models and a picture.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "detection/detection_pipeline.h"
#include "mapping/static_map.h"
#include "sensors/scan_source.h"
#include "site/site.h"

namespace laflector::maptool {

struct MapJobOptions {
  std::string out_dir;                   ///< created if missing
  detection::DetectorOptions detector;   ///< background + clustering + classification
  mapping::StaticMapOptions map;
  int picture_max_px = 1200;             ///< longer side of moving_points.png
  bool quiet = false;
  std::vector<std::string> topics;       ///< --topic: the scan topics read (sensors::SiteResolver's `selected`)
};

struct MovingPoint {
  int64_t stamp_ns = 0;
  int sensor = 0;           ///< index into the site's sensors
  Eigen::Vector2d p_site{0, 0};
};

struct SensorSummary {
  std::string name;
  int64_t scans = 0;
  std::size_t beams = 0;
  double learnt_fraction = 0.0;  ///< beams with a background
  int64_t moving_points = 0;
  int64_t detections = 0;
  bool in_map = false;           ///< its pose is known (or it is the only sensor)
};

struct MapJobResult {
  std::vector<SensorSummary> sensors;
  int64_t scans_skipped = 0;     ///< scans of topics the site does not name
  std::vector<MovingPoint> moving_points;
  mapping::StaticMap map;
  std::vector<std::string> written;  ///< files written
  int64_t first_stamp_ns = 0, last_stamp_ns = 0;
};

/// Opens the recording (again) for each pass.
using SourceFactory = std::function<std::unique_ptr<sensors::ScanSource>()>;

/// Two passes over the recording: learn, then extract with the learnt
/// background and the map. Scans are assigned to sensors by topic, then by
/// sensor name; with a single sensor in the site every scan of the
/// recording's only scan topic is that sensor's. Sensors without a pose are
/// placed at the identity when the site has only one sensor, else they are
/// left out of the map (their background is still written).
MapJobResult runMapJob(const site::Site& site, const SourceFactory& open, const MapJobOptions& options);

/// laflector-map: loads the site (and the optional detector options YAML),
/// opens the recording with sensors::openRecording, runs the job and prints a
/// summary to stdout.
void runMapApp(const std::string& site_path, const std::string& input, const std::string& out_dir,
               const std::string& options_path, bool quiet, const std::vector<std::string>& topics = {});

/// Renders moving_points.png: the map, the sensors and the moving points
/// coloured by time (a colour bar gives the seconds).
void renderMovingPoints(const site::Site& site, const MapJobResult& result, const std::string& path,
                        int max_px);

}  // namespace laflector::maptool
