#include "calibration/calibrate_job.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/site_summary_t.hpp>
#include <nlohmann/json.hpp>

#include "calibration/bump_check.h"
#include "calibration/map_io.h"
#include "common/error.h"
#include "common/time.h"
#include "mapping/background_model.h"
#include "sensors/scan_source.h"
#include "sensors/site_resolver.h"

namespace laflector::calibration {
namespace fs = std::filesystem;
using geometry::Pose2;

namespace {

void publishSummary(const std::string& url, const site::Site& site, const CalibrationResult& r) {
  lcm::LCM lc(url);
  if (!lc.good()) throw ConfigError("--lcm-url: cannot open LCM at '" + url + "'");
  laflector_lcm::site_summary_t m{};
  m.utime = std::chrono::duration_cast<std::chrono::microseconds>(
                std::chrono::system_clock::now().time_since_epoch()).count();
  m.site = site.name;
  m.nsensors = static_cast<int32_t>(r.sensors.size());
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& q = r.quality[i];
    m.sensor.push_back(r.sensors[i]);
    m.x.push_back(r.T_site_sensor[i].x);
    m.y.push_back(r.T_site_sensor[i].y);
    m.yaw.push_back(r.T_site_sensor[i].yaw);
    m.residual_rms_m.push_back(q.residual_rms_m);
    m.sigma_xy_m.push_back(q.covariance_ok ? q.sigma_xy_m : -1.0);
    m.sigma_yaw_rad.push_back(q.covariance_ok ? q.sigma_yaw_rad : -1.0);
    m.well_constrained.push_back(q.well_constrained ? 1 : 0);
  }
  if (lc.publish("SITE", &m) != 0) throw InputError("--lcm-url: publishing SITE failed");
}

}  // namespace

std::string qualityTable(const CalibrationResult& r) {
  std::ostringstream os;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-16s %9s %9s %9s %-14s %9s %8s %7s %9s %9s %s\n", "sensor", "x_m", "y_m",
                "yaw_deg", "initial", "resid_cm", "overlap", "people", "sxy_cm", "syaw_deg", "ok");
  os << buf;
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& q = r.quality[i];
    const auto& T = r.T_site_sensor[i];
    std::snprintf(buf, sizeof buf, "%-16s %9.3f %9.3f %9.2f %-14s %9.2f %8.2f %7d %9.2f %9.3f %s\n",
                  r.sensors[i].c_str(), T.x, T.y, geometry::radToDeg(T.yaw), q.initial_from.c_str(),
                  q.residual_rms_m * 100.0, q.overlap_fraction, q.people_pairs,
                  q.covariance_ok ? q.sigma_xy_m * 100.0 : -1.0,
                  q.covariance_ok ? geometry::radToDeg(q.sigma_yaw_rad) : -1.0,
                  q.pinned ? "pinned" : q.well_constrained ? "yes" : ("NO " + q.verdict).c_str());
    os << buf;
  }
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& q = r.quality[i];
    if (!q.warning.empty()) os << "WARNING " << r.sensors[i] << ": " << q.warning << "\n";
    if (!q.advice.empty()) os << "TO FIX " << r.sensors[i] << ": " << q.advice << "\n";
    if (q.pinned || q.verdict == "unplaced") continue;
    int ruled_out = 0;
    for (const auto& h : q.alternatives) ruled_out += h.ruled_out_by_people;
    std::snprintf(buf, sizeof buf,
                  "people %s: %d seen together with another sensor (%d of %d samples agree); walls alone: sigma %s "
                  "along (%.2f, %.2f)%s\n",
                  r.sensors[i].c_str(), q.people.shared_people, q.people.agree, q.people.expected,
                  q.walls_sigma_xy_m < 0 ? "undetermined" : (std::to_string(q.walls_sigma_xy_m * 100).substr(0, 5) + " cm").c_str(),
                  q.walls_weak_direction.x(), q.walls_weak_direction.y(),
                  ruled_out ? (", " + std::to_string(ruled_out) + " pose(s) the walls fit as well ruled out by people").c_str()
                            : "");
    os << buf;
  }
  os << "solver: " << (r.usable ? "" : "NOT USABLE: ") << r.solver_summary << "\n";
  return os.str();
}

std::string qualityJson(const CalibrationResult& r) {
  nlohmann::json j;
  j["converged"] = r.converged;
  j["usable"] = r.usable;
  j["solver_summary"] = r.solver_summary;
  j["iterations"] = r.iterations;
  j["people_sigma_m"] = r.people_sigma_m;
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& q = r.quality[i];
    const auto& T = r.T_site_sensor[i];
    nlohmann::json s;
    s["name"] = r.sensors[i];
    s["pose"] = {{"x", T.x}, {"y", T.y}, {"yaw_deg", geometry::radToDeg(T.yaw)}};
    s["pinned"] = q.pinned;
    s["initial_from"] = q.initial_from;
    s["residual_rms_m"] = q.residual_rms_m;
    s["residual_points"] = q.residual_points;
    s["overlap_fraction"] = q.overlap_fraction;
    s["people_pairs"] = q.people_pairs;
    s["people_rms_m"] = q.people_rms_m;
    s["covariance_ok"] = q.covariance_ok;
    std::vector<double> cov(q.covariance.data(), q.covariance.data() + 9);
    s["covariance_x_y_yaw"] = cov;
    s["sigma_xy_m"] = q.covariance_ok ? q.sigma_xy_m : -1.0;
    s["sigma_yaw_deg"] = q.covariance_ok ? geometry::radToDeg(q.sigma_yaw_rad) : -1.0;
    s["weak_direction"] = {q.weak_direction.x(), q.weak_direction.y()};
    s["well_constrained"] = q.well_constrained;
    s["verdict"] = q.verdict;
    s["ambiguous"] = q.ambiguous;
    s["people_contradict"] = q.people_contradict;
    s["warning"] = q.warning;
    s["advice"] = q.advice;
    s["walls_sigma_xy_m"] = q.walls_sigma_xy_m;
    s["walls_sigma_yaw_deg"] = q.walls_sigma_yaw_rad < 0 ? -1.0 : geometry::radToDeg(q.walls_sigma_yaw_rad);
    s["walls_weak_direction"] = {q.walls_weak_direction.x(), q.walls_weak_direction.y()};
    s["landscape_spread_m"] = q.landscape_spread_m;
    s["landscape_spread_deg"] = geometry::radToDeg(q.landscape_spread_rad);
    s["shared_people"] = q.people.shared_people;
    s["people_agree_samples"] = q.people.agree;
    s["people_expected_samples"] = q.people.expected;
    s["alternatives"] = nlohmann::json::array();
    for (const auto& h : q.alternatives) {
      s["alternatives"].push_back({{"pose", {{"x", h.T_site_sensor.x}, {"y", h.T_site_sensor.y},
                                             {"yaw_deg", geometry::radToDeg(h.T_site_sensor.yaw)}}},
                                   {"relation", h.relation},
                                   {"matched_points", h.matched_points},
                                   {"conflicts", h.conflicts},
                                   {"people_agree_samples", h.people.agree},
                                   {"people_expected_samples", h.people.expected},
                                   {"ruled_out_by_people", h.ruled_out_by_people}});
    }
    j["sensors"].push_back(s);
  }
  for (const auto& e : r.edges) {
    j["pairs"].push_back({{"a", r.sensors[e.i]},
                          {"b", r.sensors[e.j]},
                          {"static_overlap", e.static_overlap},
                          {"static_ambiguous", e.static_ambiguous},
                          {"people_inliers", e.people_inliers},
                          {"people_ambiguous", e.people_ambiguous},
                          {"agrees_with_result", e.in_tree}});
  }
  return j.dump(2) + "\n";
}

CalibrateJobResult runCalibrateJob(const CalibrateJobOptions& o, std::ostream& out) {
  if (o.site_path.empty() || o.input_path.empty() || o.out_path.empty()) {
    throw ConfigError("calibrate: --site, --input and --out are required");
  }
  CalibrateJobResult job;
  job.site = site::loadSite(o.site_path);
  site::Site& site = job.site;

  // Read every scan of the site's sensors (the rule every app shares: sensors/site_resolver.h).
  sensors::SourceOptions so;
  so.quiet = true;
  so.topics = o.topics;
  auto src = sensors::openRecording(o.input_path, so);
  sensors::SiteResolver resolver(site, *src, o.topics);
  if (!resolver.note().empty()) out << "laflector-calibrate: " << resolver.note() << "\n";
  std::map<std::string, SensorRecording> recs;
  sensors::Scan scan;
  int64_t first_ns = -1;
  while (src->next(scan)) {
    const int k = resolver.sensorFor(scan);
    const site::SensorConfig* s = k >= 0 ? &site.sensors[static_cast<std::size_t>(k)] : nullptr;
    if (!s) {
      ++job.scans_ignored;
      continue;
    }
    if (first_ns < 0) first_ns = scan.stamp_ns;
    if (scan.stamp_ns - first_ns < static_cast<int64_t>(o.skip_s * 1e9)) continue;
    if (o.max_duration_s > 0 &&
        scan.stamp_ns - first_ns > static_cast<int64_t>((o.skip_s + o.max_duration_s) * 1e9))
      break;
    scan.sensor = s->name;
    auto& r = recs[s->name];
    r.sensor = s->name;
    r.scans.push_back(scan);
    ++job.scans_read;
  }
  std::vector<SensorRecording> ordered;
  for (const auto& s : site.sensors) {
    auto it = recs.find(s.name);
    if (it == recs.end() || it->second.scans.empty()) {
      throw InputError(o.input_path + ": no scans for sensor '" + s.name + "' (topic '" + s.topic + "', channel '" +
                       s.channel + "'); scan topics in the recording: " + resolver.describeTopics());
    }
    ordered.push_back(std::move(it->second));
  }

  CalibrationOptions co;
  co.use_people = o.use_people;
  std::vector<std::unique_ptr<SensorModel>> models;
  for (const auto& r : ordered) models.push_back(std::make_unique<SensorModel>(buildSensorModel(r, co)));
  const bool plan = !o.floor_plan.empty();
  const bool recal = !o.recalibrate_sensor.empty();
  std::size_t recal_k = 0;
  if (recal) {
    if (plan) throw ConfigError("--recalibrate and --floor-plan cannot be combined");
    const site::SensorConfig* rs = site.findByName(o.recalibrate_sensor);
    if (!rs) throw ConfigError("--recalibrate: sensor '" + o.recalibrate_sensor + "' is not in " + o.site_path);
    recal_k = static_cast<std::size_t>(rs - site.sensors.data());
    for (const auto& s : site.sensors)
      if (!s.pose) throw ConfigError("--recalibrate: " + o.site_path + " has no pose for '" + s.name + "' (calibrate it first)");
    if (site.sensors.size() < 2) throw ConfigError("--recalibrate needs at least two sensors");
  }
  CalibrationResult r;
  if (recal) {
    const Pose2 before = *site.sensors[recal_k].pose;
    r = recalibrateSensor(models, site::sensorPoses(site), recal_k, ordered[recal_k], co);
    const Pose2 d = before.inverse() * r.T_site_sensor[recal_k];
    char buf[256];
    std::snprintf(buf, sizeof buf, "recalibrated %s: moved %.1f cm, %.2f deg (in its old frame: %.3f, %.3f m)\n",
                  o.recalibrate_sensor.c_str(), 100.0 * std::hypot(d.x, d.y), geometry::radToDeg(d.yaw), d.x, d.y);
    out << buf;
  } else if (plan) {
    // The floor plan is model 0, pinned at the identity: it fixes the frame.
    const FloorPlan fp = loadFloorPlan(o.floor_plan);
    if (fp.occupied_m.empty()) throw InputError(o.floor_plan + ": the floor plan has no occupied cell");
    models.insert(models.begin(), std::make_unique<SensorModel>(floorPlanModel("floor_plan", fp.occupied_m, co)));
    co.pinned_sensor = "floor_plan";
  } else {
    const std::string pin = o.pinned_sensor.empty() ? site.sensors.front().name : o.pinned_sensor;
    const site::SensorConfig* ps = site.findByName(pin);
    if (!ps) throw ConfigError("--pin: sensor '" + pin + "' is not in " + o.site_path);
    co.pinned_sensor = pin;
    co.pinned_pose = ps->poseOrIdentity();  // keeps the user's frame when the pinned pose is given
  }
  if (!recal) r = calibrateModels(models, co);
  if (plan) {
    // Drop the floor plan from the per-sensor results.
    r.sensors.erase(r.sensors.begin());
    r.T_site_sensor.erase(r.T_site_sensor.begin());
    r.initial.erase(r.initial.begin());
    r.quality.erase(r.quality.begin());
    std::vector<PairEdge> edges;
    for (auto e : r.edges) {
      if (e.i == 0) continue;
      --e.i;
      --e.j;
      edges.push_back(e);
    }
    r.edges = edges;
    models.erase(models.begin());
  }

  // Outputs.
  for (std::size_t i = 0; i < site.sensors.size(); ++i) site.sensors[i].pose = r.T_site_sensor[i];
  const fs::path out_path(o.out_path);
  const fs::path out_dir = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  const fs::path map_dir = o.map_dir.empty() ? out_dir : fs::path(o.map_dir);
  std::vector<const StaticEnvironment*> envs;
  for (const auto& m : models) envs.push_back(&m->env);
  const FusedMapFiles mf = writeFusedMap(envs, r.T_site_sensor, map_dir.string());
  job.map_yaml = mf.yaml;
  fs::create_directories(map_dir);
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    // The per-beam background the tracker learns online, learnt here over the
    // calibration recording: the reference a bump is detected against.
    mapping::BackgroundModel bg;
    for (const auto& sc : ordered[i].scans) {
      try {
        bg.update(sc);
      } catch (const InputError&) {
        // another beam layout than the first scan's: not this background
      }
    }
    if (bg.beams() == 0) continue;
    const std::string p = (map_dir / ("background_" + site.sensors[i].name + ".yaml")).string();
    bg.save(p);
    job.background_files.push_back(p);
  }
  site.map = fs::relative(fs::absolute(mf.yaml), fs::absolute(out_dir)).string();
  fs::create_directories(out_dir);
  site::saveSite(site, o.out_path);
  job.overlay_png = o.overlay_png.empty() ? (out_dir / (out_path.stem().string() + "_overlay.png")).string()
                                          : o.overlay_png;
  writeOverlayPng(envs, r.sensors, r.T_site_sensor, job.overlay_png, 1400, &r.quality);
  out << qualityTable(r);
  if (!o.report_json.empty()) {
    std::ofstream j(o.report_json);
    j << qualityJson(r);
    if (!j) throw InputError("--report-json: cannot write " + o.report_json);
  }
  if (!o.truth_site.empty()) {
    // Errors relative to the pinned sensor (the frame is only defined up to it).
    const site::Site truth = site::loadSite(o.truth_site);
    const std::size_t pin = static_cast<std::size_t>(std::distance(
        r.sensors.begin(), std::find(r.sensors.begin(), r.sensors.end(), plan ? r.sensors.front() : co.pinned_sensor)));
    const site::SensorConfig* tp = truth.findByName(r.sensors[pin]);
    if (!tp || !tp->pose) throw ConfigError("--truth: " + o.truth_site + " has no pose for '" + r.sensors[pin] + "'");
    out << "calibration error vs " << o.truth_site << " (relative to " << r.sensors[pin] << "):";
    for (std::size_t i = 0; i < r.sensors.size(); ++i) {
      const site::SensorConfig* ts = truth.findByName(r.sensors[i]);
      if (!ts || !ts->pose) throw ConfigError("--truth: " + o.truth_site + " has no pose for '" + r.sensors[i] + "'");
      const Pose2 e = r.T_site_sensor[pin].inverse() * r.T_site_sensor[i];
      const Pose2 t = tp->pose->inverse() * *ts->pose;
      job.truth_error_m.push_back(std::hypot(e.x - t.x, e.y - t.y));
      job.truth_error_yaw_rad.push_back(std::abs(geometry::wrapAngle(e.yaw - t.yaw)));
      char buf[128];
      std::snprintf(buf, sizeof buf, " %s %.1f cm %.2f deg", r.sensors[i].c_str(), job.truth_error_m.back() * 100,
                    geometry::radToDeg(job.truth_error_yaw_rad.back()));
      out << buf << (i + 1 < r.sensors.size() ? ";" : "\n");
    }
  }
  if (!o.lcm_url.empty()) publishSummary(o.lcm_url, site, r);
  out << "calibrated site: " << o.out_path << "; map: " << mf.yaml << "; overlay: " << job.overlay_png << "\n";
  job.calibration = std::move(r);
  job.models = std::move(models);
  return job;
}

}  // namespace laflector::calibration
