#include "detect_app/detect_app.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "sensors/scan_source.h"

namespace laflector::detect_app {

void addDetectFlags(CLI::App& app, DetectArgs& a) {
  app.description("Per-scan person detections of a recording as CSV t,sensor,x,y,score\n"
                  "(t: scan stamp [s], x,y: sensor frame [m], one row per detected person).");
  app.add_option("--input", a.input, "recording (ROS 1/2 bag, rawlog, LCM log)")->required();
  app.add_option("--detector", a.detector, "heuristic | trees | cnn")->capture_default_str();
  app.add_option("--detections-csv", a.csv, "output CSV")->required();
  app.add_option("--topic", a.topics, "scan topic(s) to read (default: every scan topic)");
  app.add_flag("--no-background", a.no_background, "no background model: cluster every valid return (moving platform)");
  app.add_option("--options", a.options, "detector options YAML (DetectorOptions); flags override it");
  app.add_option("--model", a.model, "learned detectors: model file (default: the shipped one)");
  app.add_option("--min-score", a.min_score, "learned detectors: drop detections below this score");
  app.add_option("--mount", a.mount, "scan plane: leg | torso")->capture_default_str();
  app.add_option("--clock", a.clock, "stamp written as t: header | record")->capture_default_str();
  app.add_flag("--quiet", a.quiet, "no summary line");
}

DetectSummary runDetect(const DetectArgs& a, std::ostream& out) {
  detection::DetectorOptions o = a.options.empty() ? detection::DetectorOptions{} : detection::DetectorOptions::fromYaml(a.options);
  o.detector = a.detector;
  if (a.no_background) o.use_background = false;
  if (!a.model.empty()) o.learned.model = a.model;
  if (a.min_score >= 0) o.learned.min_score = a.min_score;
  o.learn_online = false;  // learnt over the whole recording first, then fixed
  if (a.mount != "leg" && a.mount != "torso") throw ConfigError("--mount must be leg or torso, not '" + a.mount + "'");
  if (a.clock != "header" && a.clock != "record") throw ConfigError("--clock must be header or record, not '" + a.clock + "'");
  const site::MountHeight mount = a.mount == "torso" ? site::MountHeight::kTorso : site::MountHeight::kLeg;
  // Builds the detector once up front: a bad name or model fails before any reading.
  o.validate("laflector-detect");
  detection::DetectionPipeline probe("laflector-detect", mount, o);

  sensors::SourceOptions so;
  so.quiet = a.quiet;
  so.topics = a.topics;
  so.clock = a.clock == "record" ? sensors::Clock::kRecordTime : sensors::Clock::kHeaderStamp;
  const std::vector<sensors::Scan> scans = sensors::readAllScans(a.input, so);
  std::map<std::string, std::unique_ptr<detection::DetectionPipeline>> pipes;
  auto pipe = [&](const std::string& sensor) -> detection::DetectionPipeline& {
    auto& p = pipes[sensor];
    if (!p) p = std::make_unique<detection::DetectionPipeline>(sensor, mount, o);
    return *p;
  };
  if (o.use_background)
    for (const auto& s : scans) pipe(s.sensor).background()->update(s);

  std::ofstream f(a.csv, std::ios::binary);
  if (!f) throw InputError(a.csv + ": cannot write");
  f << "t,sensor,x,y,score\n";
  DetectSummary sum;
  const auto t0 = std::chrono::steady_clock::now();
  char line[256];
  for (const auto& s : scans) {
    const auto d = pipe(s.sensor).process(s);
    ++sum.scans;
    for (const auto& det : d.detections) {
      std::snprintf(line, sizeof line, "%lld.%06lld,%s,%.4f,%.4f,%.4f\n", static_cast<long long>(s.stamp_ns / 1'000'000'000),
                    static_cast<long long>((s.stamp_ns % 1'000'000'000) / 1000), s.sensor.c_str(), det.position_m.x(),
                    det.position_m.y(), det.likelihood);
      f << line;
      ++sum.detections;
    }
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!f.flush()) throw InputError(a.csv + ": cannot write");
  if (!a.quiet)
    out << "laflector-detect: " << sum.scans << " scans, " << sum.detections << " detections (" << o.detector
        << (o.use_background ? ", background learnt over the recording" : ", no background") << ") -> " << a.csv << "\n";
  return sum;
}

}  // namespace laflector::detect_app
