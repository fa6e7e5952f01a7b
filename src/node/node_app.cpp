#include "node/node_app.h"

#include <iostream>
#include <memory>

#include <lcm/lcm-cpp.hpp>

#include "calibration/bump_check.h"
#include "common/error.h"
#include "common/time.h"
#include "detection/detection_pipeline.h"
#include "detection/lcm_detection_codec.h"
#include "mapping/background_model.h"
#include "sensors/hwdriver_source.h"
#include "sensors/lcm_live_source.h"
#include "sensors/sim_hokuyo_device.h"
#include "sensors/sim_room.h"

namespace laflector::node {

namespace {

SourceFactory recordingFactory(const NodeAppOptions& o) {
  sensors::SourceOptions so;
  if (!o.topic.empty()) so.topics = {o.topic};
  so.quiet = o.node.quiet;
  const std::string path = o.input;
  sensors::openRecording(path, so);  // a missing or unreadable recording fails now, naming the file
  return [path, so] { return sensors::openRecording(path, so); };
}

}  // namespace

NodeStats runNodeApp(const NodeAppOptions& options) {
  NodeAppOptions o = options;
  const int kinds = (!o.input.empty()) + (!o.driver_ini.empty()) + (o.sim_frames > 0) + (o.sim_device ? 1 : 0);
  if (kinds != 1)
    throw ConfigError("laflector-node: give exactly one source: --input, --driver-ini, --sim or --sim-frames");
  SourceFactory factory;
  if (!o.input.empty()) {
    factory = recordingFactory(o);
    o.node.live = false;
  } else if (o.sim_frames > 0) {
    sensors::SimRoomOptions so;
    so.rate_hz = o.sim_rate_hz;
    const int64_t frames = o.sim_frames;
    const std::string sensor = o.node.sensor;
    const int64_t start_ns = utimeToNs(wallUtime());
    factory = [so, frames, sensor, start_ns] {
      return std::unique_ptr<sensors::ScanSource>(new sensors::SimRoomSource(so, frames, start_ns, sensor));
    };
    o.node.live = false;
  }
  std::unique_ptr<sensors::SimHokuyoDevice> device;
  if (!o.driver_ini.empty() || o.sim_device) {
    sensors::HwDriverOptions ho;
    ho.sensor = o.node.sensor;
    ho.no_scan_timeout_s = o.device_timeout_s;
    ho.stop = &globalStopFlag();
    ho.verbose = !o.node.quiet && false;
    if (o.sim_device) {
      // The simulated Hokuyo in this process, read through the real MRPT driver.
      sensors::SimHokuyoOptions so;
      so.port = 0;
      so.rate_hz = o.sim_rate_hz;
      device = std::make_unique<sensors::SimHokuyoDevice>(so);
      ho.section = "SIM";
      ho.ini_text = "[SIM]\ndriver = CHokuyoURG\nIP_DIR = 127.0.0.1\ndisable_firmware_timestamp = true\nPORT_DIR = " +
                    std::to_string(device->port()) + "\n";
    } else {
      if (o.driver_section.empty()) throw ConfigError("laflector-node: --driver-ini needs --driver-section");
      ho.ini_path = o.driver_ini;
      ho.section = o.driver_section;
      sensors::driverClassOf(ho.ini_path, ho.section);  // bad file/section: fail now, not in the retry loop
    }
    factory = [ho] { return std::unique_ptr<sensors::ScanSource>(new sensors::HwDriverSource(ho)); };
    o.node.live = true;
  }
  std::shared_ptr<detection::DetectionPipeline> pipe;
  if (o.detections) {
    if (o.mount != "leg" && o.mount != "torso") throw ConfigError("laflector-node: --mount must be 'leg' or 'torso'");
    detection::DetectorOptions det;
    if (!o.detector_options.empty()) det = detection::DetectorOptions::fromYaml(o.detector_options);
    pipe = std::make_shared<detection::DetectionPipeline>(
        o.node.sensor, o.mount == "torso" ? site::MountHeight::kTorso : site::MountHeight::kLeg, det);
    if (!o.background.empty()) {
      auto model = mapping::BackgroundModel::load(o.background, det.background);
      if (!model.sensor().empty() && model.sensor() != o.node.sensor && !o.node.quiet)
        std::cerr << "laflector-node[" << o.node.sensor << "]: background " << o.background << " was learnt for sensor '"
                  << model.sensor() << "'\n";
      pipe->setBackground(std::move(model));
    }
  } else if (!o.background.empty() || !o.detector_options.empty()) {
    throw ConfigError("laflector-node: --background and --detector-options need --detections");
  }
  Node node(o.node, factory);
  std::shared_ptr<calibration::BumpWatch> watch;
  const std::string reference = o.bump_reference.empty() ? o.background : o.bump_reference;
  if (!reference.empty()) {
    const calibration::BumpWatchOptions bo = o.bump_options.empty()
                                                 ? calibration::BumpWatchOptions()
                                                 : calibration::BumpWatchOptions::fromYaml(o.bump_options);
    watch = std::make_shared<calibration::BumpWatch>(
        calibration::staticEnvironmentFromBackground(mapping::BackgroundModel::load(reference)), bo);
    auto message = std::make_shared<std::string>();
    const std::string sensor = o.node.sensor;
    const bool quiet = o.node.quiet;
    node.addScanHook([watch, message, sensor, quiet, bo](const sensors::Scan& scan, lcm::LCM&) {
      if (!watch->add(scan)) return;
      if (watch->state() == calibration::BumpState::kBumped) {
        *message = "sensor " + sensor + " BUMPED: background mismatch " + std::to_string(watch->mismatch()) +
                   " above " + std::to_string(bo.check.threshold) + " for " + std::to_string(bo.hold_s) +
                   " s; recalibrate it (laflector-calibrate --recalibrate " + sensor + ")";
        if (!quiet) std::cerr << "laflector-node[" << sensor << "]: " << *message << "\n";
      }
    });
    node.setBackgroundCheck([watch, message] {
      BackgroundCheck c;
      c.mismatch = watch->mismatch();
      c.bumped = watch->state() == calibration::BumpState::kBumped;
      c.message = *message;
      return c;
    });
  } else if (!o.bump_options.empty()) {
    throw ConfigError("laflector-node: --bump-options needs --bump-reference or --background");
  }
  if (pipe) {
    const std::string channel = o.detections_channel.empty() ? "DETECTIONS_" + o.node.sensor : o.detections_channel;
    auto skipped = std::make_shared<int64_t>(0);
    const bool quiet = o.node.quiet;
    node.addScanHook([pipe, channel, skipped, quiet, watch](const sensors::Scan& scan, lcm::LCM& lcm) {
      if (watch && !watch->useDetections()) return;  // moved since calibration: they would be placed wrong
      try {
        const auto msg = detection::toLcm(pipe->process(scan));
        lcm.publish(channel, &msg);
      } catch (const InputError& e) {  // e.g. a scan whose beam count does not match the loaded background
        if ((*skipped)++ < 3 && !quiet) std::cerr << "laflector-node: no detections for a scan: " << e.what() << "\n";
      }
    });
  }
  installStopSignals();
  const NodeStats st = node.run();
  if (!o.node.quiet)
    std::cerr << "laflector-node[" << o.node.sensor << "]: " << st.scans_published << " scans published, "
              << st.scans_dropped << " dropped, " << st.reconnects << " reconnects (" << st.ended_because << ")\n";
  return st;
}

}  // namespace laflector::node
