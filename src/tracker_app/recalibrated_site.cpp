#include "tracker_app/recalibrated_site.h"

#include <filesystem>
#include <iostream>

#include "calibration/map_io.h"
#include "common/error.h"
#include "mapping/background_model.h"
#include "tracker_app/bump_guard.h"

namespace laflector::tracker_app {

std::string saveRecalibratedSite(const TrackerPipeline& pipe, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error("--recalibrated-out: cannot create " + dir);
  const BumpGuard* guard = pipe.bumpGuard();
  site::Site site = pipe.site();
  std::vector<const calibration::StaticEnvironment*> envs;
  std::vector<geometry::Pose2> poses;
  for (std::size_t i = 0; i < site.sensors.size(); ++i) {
    const int k = static_cast<int>(i);
    const std::string out = (fs::path(dir) / ("background_" + site.sensors[i].name + ".yaml")).string();
    if (!guard || !guard->watch(k).hasReference()) continue;
    envs.push_back(&guard->watch(k).reference());
    poses.push_back(site.sensors[i].poseOrIdentity());
    const detection::DetectionPipeline* det = pipe.detector(k);
    if (guard->recalibrations(k) > 0 && det && det->background()) {
      det->background()->save(out);  // learnt from the scans it was recalibrated from, and since
    } else if (!fs::equivalent(guard->referencePath(k), out, ec)) {
      fs::copy_file(guard->referencePath(k), out, fs::copy_options::overwrite_existing, ec);
      if (ec) throw Error("--recalibrated-out: cannot write " + out + ": " + ec.message());
    }
  }
  if (!envs.empty()) {
    const calibration::FusedMapFiles mf = calibration::writeFusedMap(envs, poses, dir);
    site.map = fs::path(mf.yaml).filename().string();
  }
  const std::string path = (fs::path(dir) / "site.yaml").string();
  site::saveSite(site, path);
  return path;
}

void onBumpEvent(const TrackerPipeline& pipe, const calibration::BumpEvent& e, const std::string& recalibrated_out,
                 bool quiet) {
  if (!quiet) std::cerr << "laflector-tracker: " << e.message << "\n";
  if (e.kind == calibration::BumpEvent::Kind::kRecalibrated && !recalibrated_out.empty()) {
    const std::string path = saveRecalibratedSite(pipe, recalibrated_out);
    if (!quiet) std::cerr << "laflector-tracker: recalibrated site written to " << path << "\n";
  }
}

}  // namespace laflector::tracker_app
