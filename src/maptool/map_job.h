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
  /// Learn the backgrounds from the quietest stretch of this many seconds
  /// only: the one with the fewest returns in front of the background the
  /// whole recording teaches (1 s steps). 0, or a recording no longer than
  /// this: all of it. (A person who stands through the whole recording is in
  /// that background too: no stretch can show the site without them.)
  double quietest_s = 0.0;
  /// Write the backgrounds as the site's empty-site reference: every surface
  /// hit in at least reference_min_fraction of the time learnt is background
  /// (BackgroundModel::promoteSteady; a few seconds of an empty site
  /// suffice), and the site file gets `reference: <out_dir>` (relative to it).
  bool reference = false;
  double reference_min_fraction = 0.3;
  /// Site file written with the reference key; empty: the input site file.
  std::string site_out;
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
  /// The stretch the backgrounds were learnt from (the whole recording
  /// unless quietest_s chose one) [ns].
  int64_t learnt_from_ns = 0, learnt_to_ns = 0;
  /// Returns in front of the whole recording's background in that stretch
  /// (-1 when quietest_s was not asked).
  int64_t quietest_foreground = -1;
  std::string site_written;  ///< site file with the reference key (reference only)
};

/// Start of the quietest window: `counts[b]` are the foreground returns in
/// second b; the window of `window_bins` consecutive seconds with the
/// fewest (the earliest of equals). 0 when counts has no more than
/// window_bins entries.
std::size_t quietestWindow(const std::vector<int64_t>& counts, std::size_t window_bins);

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
               const std::string& options_path, bool quiet, const std::vector<std::string>& topics = {},
               double quietest_s = 0.0, bool reference = false, const std::string& site_out = "");

/// Renders moving_points.png: the map, the sensors and the moving points
/// coloured by time (a colour bar gives the seconds).
void renderMovingPoints(const site::Site& site, const MapJobResult& result, const std::string& path,
                        int max_px);

}  // namespace laflector::maptool
