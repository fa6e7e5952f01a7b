#pragma once
/// @file What `laflector-node` does with its flags: picks the source (a live
/// driver, the simulated device, or a recording), runs the Node, reports.

#include <string>

#include "node/node.h"

namespace laflector::node {

struct NodeAppOptions {
  NodeOptions node;
  std::string input;           ///< a recording (--input)
  std::string topic;           ///< topic/channel of the recording to publish (--topic); empty = the only/first one
  std::string driver_ini;      ///< MRPT hwdrivers .ini (--driver-ini)
  std::string driver_section;  ///< section of it (--driver-section)
  int64_t sim_frames = 0;      ///< > 0: an in-process simulated room of this many frames, paced like a recording
  bool sim_device = false;     ///< --sim: start the simulated Hokuyo and read it through the real MRPT driver
  double sim_rate_hz = 10.0;   ///< scan rate of the simulated room/device
  double device_timeout_s = 2.0;  ///< a live device with no scan for this long is reopened [s]
  /// --detections: also run the detection pipeline on the node and publish
  /// DETECTIONS_<name> (detections_t) for every scan, so raw scans need not
  /// cross the network.
  bool detections = false;
  std::string background;        ///< --background: a learnt background_<name>.yaml; empty = learn online
  std::string detector_options;  ///< --detector-options: DetectorOptions YAML
  std::string mount = "leg";     ///< --mount: leg or torso (scan plane height)
  std::string detections_channel;  ///< empty = "DETECTIONS_" + sensor
  /// --bump-reference: the sensor's reference background (background_<name>.yaml
  /// beside a calibrated site's map); empty = --background when given. With
  /// one, STATUS_<name> carries background_mismatch and BUMPED, and
  /// DETECTIONS_<name> are withheld while the sensor is suspect or bumped.
  std::string bump_reference;
  std::string bump_options;        ///< --bump-options: calibration::BumpWatchOptions YAML
};

/// Builds the source, runs the node, prints a one-line summary to stderr
/// (unless quiet) and returns the totals. Throws ConfigError/InputError.
NodeStats runNodeApp(const NodeAppOptions& options);

}  // namespace laflector::node
