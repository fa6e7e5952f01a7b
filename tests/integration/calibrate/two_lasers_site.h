#pragma once
// The site file of ../shared/data/ros1/two_lasers_walkers.bag (front and back
// laser of a parked robot, no poses) and laflector-calibrate's options for it,
// shared by the tests that calibrate that bag.

#include <fstream>
#include <string>

#include "calibration/calibrate_job.h"

namespace laflector::testing {

/// Writes DIR/site.yaml; the options calibrate `bag` into DIR/calibrated.yaml.
inline calibration::CalibrateJobOptions twoLasersCalibration(const std::string& dir, const std::string& bag) {
  {
    std::ofstream s(dir + "/site.yaml");
    s << "name: two_lasers\nsensors:\n  - name: front_laser\n    topic: front_laser_link\n"
         "  - name: back_laser\n    topic: back_laser_link\n";
  }
  calibration::CalibrateJobOptions o;
  o.site_path = dir + "/site.yaml";
  o.input_path = bag;
  o.out_path = dir + "/calibrated.yaml";
  return o;
}

}  // namespace laflector::testing
