#pragma once
/// @file The whole job of laflector-calibrate, as a library call so tests can
/// run it: read the site file and the recording, calibrate every sensor,
/// write the calibrated site file (input sensors and keys kept, `pose`
/// filled), the fused map, the overlay PNG and the quality report.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "calibration/calibrator.h"
#include "site/site.h"

namespace laflector::calibration {

struct CalibrateJobOptions {
  std::string site_path;     ///< --site: sensors (names, topics); poses may be absent
  std::string input_path;    ///< --input: any recording sensors::openRecording() reads
  std::vector<std::string> topics;  ///< --topic: read only these scan topics (empty = all)
  std::string out_path;      ///< --out: calibrated site file
  std::string map_dir;       ///< --map-dir: fused map folder (default: the output's folder)
  std::string overlay_png;   ///< --overlay: default <out folder>/<out stem>_overlay.png
  std::string report_json;   ///< --report-json: quality report as JSON (optional)
  std::string floor_plan;    ///< --floor-plan: map_server YAML to tie the site frame to (optional)
  std::string lcm_url;       ///< --lcm-url: publish site_summary_t on SITE (optional)
  std::string pinned_sensor; ///< --pin: sensor fixing the frame (default: the first in the site file)
  std::string truth_site;    ///< --truth: a site file with the true poses (simulations): prints the errors
  bool use_people = true;    ///< --no-people turns the people term off
  double max_duration_s = 0; ///< --max-duration: use only the first seconds (0 = all)
  double skip_s = 0;         ///< --skip: ignore the first seconds (e.g. before a bump); --max-duration counts after it
  /// --recalibrate SENSOR: the site's poses are kept and only this sensor's
  /// pose is re-estimated (from its pose in --site) against the others'
  /// static environments in the recording, e.g. after it was bumped.
  std::string recalibrate_sensor;
};

struct CalibrateJobResult {
  site::Site site;                  ///< the calibrated site as written
  CalibrationResult calibration;    ///< one entry per site sensor, in site order
  std::vector<std::unique_ptr<SensorModel>> models;  ///< site sensors (a floor plan is not among them)
  std::string overlay_png, map_yaml;
  /// Per site sensor the learnt background (mapping::BackgroundModel) over
  /// the recording, saved as background_<sensor>.yaml beside map_yaml: the
  /// reference laflector-tracker and laflector-node check for bumps against.
  std::vector<std::string> background_files;
  int64_t scans_read = 0;
  int64_t scans_ignored = 0;        ///< scans of topics not in the site file
  /// With --truth: per sensor (site order) the error relative to the pinned
  /// sensor, translation [m] and yaw [rad]; empty otherwise.
  std::vector<double> truth_error_m, truth_error_yaw_rad;
};

/// Runs the job; writes the report table to `out`. Throws ConfigError /
/// InputError for bad input (a site sensor without scans is one); a poor
/// calibration is a result (see the quality report), not an exception.
CalibrateJobResult runCalibrateJob(const CalibrateJobOptions& options, std::ostream& out);

/// The quality report as a fixed-width table (one row per sensor, then warnings).
std::string qualityTable(const CalibrationResult& r);
/// The quality report as JSON (poses, per-sensor quality, pairs, solver summary).
std::string qualityJson(const CalibrationResult& r);

}  // namespace laflector::calibration
