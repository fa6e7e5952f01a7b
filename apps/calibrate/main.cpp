// laflector-calibrate: finds every sensor's pose from a recording of the site.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "calibration/calibrate_job.h"

int main(int argc, char** argv) {
  CLI::App app{"laflector-calibrate: extrinsic calibration of the site's LiDARs from a recording"};
  laflector::calibration::CalibrateJobOptions o;
  app.add_option("--site", o.site_path, "site file (sensors, topics; poses may be absent)")->required();
  app.add_option("--input", o.input_path, "recording (ROS 1/2 bag, rawlog, LCM log)")->required();
  app.add_option("--out", o.out_path, "calibrated site file to write")->required();
  app.add_option("--topic", o.topics, "read only these scan topics (a one-sensor site takes the one given)");
  app.add_option("--map-dir", o.map_dir, "fused map folder (default: the output's folder)");
  app.add_option("--overlay", o.overlay_png, "overlay PNG (default: <out>_overlay.png)");
  app.add_option("--report-json", o.report_json, "quality report as JSON");
  app.add_option("--floor-plan", o.floor_plan, "map_server map.yaml to align the site to");
  app.add_option("--pin", o.pinned_sensor, "sensor that fixes the frame (default: the first)");
  app.add_option("--max-duration", o.max_duration_s, "use only the first seconds of the recording");
  app.add_option("--skip", o.skip_s, "ignore the first seconds of the recording");
  app.add_option("--recalibrate", o.recalibrate_sensor, "keep --site's poses, re-estimate only this sensor's");
  app.add_option("--lcm-url", o.lcm_url, "publish site_summary_t on SITE");
  app.add_option("--truth", o.truth_site, "site file with the true poses: print the errors (simulations)");
  bool no_people = false;
  app.add_flag("--no-people", no_people, "do not use people as a calibration target");
  CLI11_PARSE(app, argc, argv);
  o.use_people = !no_people;
  try {
    laflector::calibration::runCalibrateJob(o, std::cout);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "laflector-calibrate: " << e.what() << "\n";
    return 1;
  }
}
