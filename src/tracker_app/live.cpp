#include "tracker_app/live.h"

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/detections_t.hpp>
#include <laflector_lcm/odometry_t.hpp>
#include <laflector_lcm/scan_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>

#include "common/error.h"
#include "common/time.h"
#include "detection/lcm_detection_codec.h"
#include "mrpt_module/client.h"
#include "platform/motion_watch.h"
#include "platform/platform_poses.h"
#include "sensors/lcm_odometry_codec.h"
#include "sensors/lcm_scan_codec.h"
#include "tracker_app/bump_guard.h"
#include "tracker_app/recalibrated_site.h"
#include "tracker_app/track_output.h"

namespace laflector::tracker_app {

namespace {

struct SensorHealth {
  int64_t last_wall_us = -1;
  int64_t scans_total = 0;
  int64_t scans_in_period = 0;
  int64_t dropped = 0;
  int64_t no_return = 0;
  int64_t invalid = 0;
  std::string last_error;
};

/// A site with `platform:`: its pose provider fed from ODOMETRY (or the
/// site's channel), each scan placed at its stamp, PLATFORM_POSE out. A
/// static site: a motion watch per sensor.
struct LivePlatform {
  std::unique_ptr<platform::PlatformPoser> poser;
  std::string odometry_channel;
  int64_t odometry_msgs = 0;
  std::vector<std::string> lost;  ///< per sensor: why its last scan had no platform pose ("" = it had one)
  std::vector<std::string> poor;  ///< per sensor: the ego-motion was poor at its last scan ("" = measured)
  platform::EgoMotionWatch ego;
  std::vector<platform::MotionWatch> watches;  ///< static site only
  std::vector<std::string> moving;              ///< per sensor: the "is moving" message, "" = not moving
};

class Handler {
 public:
  Handler(TrackerPipeline& pipe, std::vector<SensorHealth>& health, LiveResult& result, LivePlatform& plat,
          lcm::LCM& lcm, bool quiet)
      : pipe_(pipe), health_(health), result_(result), plat_(plat), lcm_(lcm), quiet_(quiet) {}

  void onOdometry(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    laflector_lcm::odometry_t msg{};
    sensors::OdometrySample s;
    std::string error;
    if (!sensors::decodeOdometryT(rbuf->data, rbuf->data_size, msg, error) || !sensors::fromLcm(msg, s, error)) {
      ++result_.bad_messages;
      if (!quiet_ && result_.bad_messages <= 3) std::cerr << "laflector-tracker: " << channel << ": " << error << "\n";
      return;
    }
    ++plat_.odometry_msgs;
    ++result_.odometry_msgs;
    plat_.poser->provider().addOdometry(s);
  }

  void onScan(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const site::SensorConfig* cfg = pipe_.site().findByChannel(channel);
    if (!cfg) return;
    const int s = static_cast<int>(cfg - pipe_.site().sensors.data());
    SensorHealth& h = health_[s];
    h.last_wall_us = wallUtime();
    laflector_lcm::scan_t msg;
    sensors::Scan scan;
    std::string error;
    if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) error = "undecodable scan_t";
    else if (!sensors::fromLcm(msg, channel, scan, error)) {}
    if (!error.empty()) {
      ++h.dropped;
      ++result_.bad_messages;
      h.last_error = channel + ": " + error;
      return;
    }
    scan.sensor = cfg->name;
    const auto beams = sensors::countBeams(scan);
    h.no_return += beams.no_return;
    h.invalid += beams.invalid;
    ++h.scans_total;
    ++h.scans_in_period;
    ++result_.scans;
    if (plat_.poser) {
      const auto T = plat_.poser->place(s, scan);
      if (!T) {
        ++result_.no_pose_scans;
        const platform::PlatformPose& p = plat_.poser->last();
        plat_.lost[s] = "no platform pose at the scan's stamp (" + platform::poseStatusName(p.status) + "): " +
                        (plat_.odometry_channel.empty() ? plat_.poser->provider().describe()
                         : plat_.odometry_msgs == 0     ? "nothing on " + plat_.odometry_channel + " yet"
                                                        : "odometry on " + plat_.odometry_channel + " is late or stopped");
        return;
      }
      plat_.lost[s].clear();
      pipe_.setSensorPose(s, *T);
      const platform::PlatformPose& pp = plat_.poser->last();
      pipe_.setPlatformMotion(s, pp.T_site_platform, pp.step_covariance, pp.status != platform::PoseStatus::kPoor);
      const std::string say = plat_.ego.add(pp);
      if (!say.empty() && !quiet_) std::cerr << "laflector-tracker: " << say << "\n";
      if (pp.status == platform::PoseStatus::kPoor) {
        if (plat_.poor[s].empty() || !say.empty())
          plat_.poor[s] = (say.empty() ? std::string("ego-motion poor") : say) + " (" + plat_.poser->provider().describe() + ")";
      } else {
        plat_.poor[s].clear();
      }
      sensors::OdometrySample out;
      out.stamp_ns = scan.stamp_ns;
      out.frame_id = "site";
      out.child_frame_id = "platform";
      out.T_odom_base = plat_.poser->last().T_site_platform;
      out.covariance = plat_.poser->last().covariance;
      const laflector_lcm::odometry_t m = sensors::toLcm(out);
      lcm_.publish(sensors::kPlatformPoseChannel, &m);
      ++result_.platform_poses_published;
    } else if (!plat_.watches.empty()) {
      if (!plat_.moving[s].empty()) {
        ++result_.moving_sensor_scans;
        return;  // a moving sensor of a static site gives no tracks
      }
      if (plat_.watches[s].add(scan)) {
        plat_.moving[s] = platform::movingSensorMessage(cfg->name, plat_.watches[s]);
        std::cerr << "laflector-tracker: " << plat_.moving[s] << "\n";
        ++result_.moving_sensor_scans;
        return;
      }
    }
    pipe_.addScan(s, scan);
  }

  void onDetections(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const site::Site& site = pipe_.site();
    int s = -1;
    for (std::size_t i = 0; i < site.sensors.size(); ++i)
      if (site.sensors[i].detectionsChannel() == channel) s = static_cast<int>(i);
    if (s < 0) return;
    SensorHealth& h = health_[s];
    h.last_wall_us = wallUtime();
    laflector_lcm::detections_t msg;
    detection::SensorDetections dets;
    std::string error;
    if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) error = "undecodable detections_t";
    else if (!detection::fromLcm(msg, dets, error)) {}
    if (!error.empty()) {
      ++h.dropped;
      ++result_.bad_messages;
      h.last_error = channel + ": " + error;
      return;
    }
    ++h.scans_total;
    ++h.scans_in_period;
    ++result_.detection_msgs;
    pipe_.addDetections(s, dets);
  }

 private:
  TrackerPipeline& pipe_;
  std::vector<SensorHealth>& health_;
  LiveResult& result_;
  LivePlatform& plat_;
  lcm::LCM& lcm_;
  bool quiet_;
};

}  // namespace

LiveResult runLive(const LiveOptions& o, const std::atomic<bool>* stop) {
  if (o.site_path.empty()) throw ConfigError("--site is required");
  const site::Site site = site::loadSite(o.site_path);
  // A service loads the MRPT module (scan matching, pictures) before its
  // first scan, not in the middle of the stream at the first match: its
  // ~0.2 s of loading would be a hiccup in the live latency.
  mrpt_module::api();
  OfflineOptions oo;
  oo.options_path = o.options_path;
  oo.detector_options_path = o.detector_options_path;
  oo.background_dir = o.background_dir;
  oo.reference_dir = o.reference_dir;
  oo.use_reference = o.use_reference;
  oo.bump_options_path = o.bump_options_path;
  oo.bump_reference_dir = o.bump_reference_dir;
  oo.auto_recalibrate = o.auto_recalibrate;
  oo.bump_check = o.bump_check;
  oo.recalibrated_out = o.recalibrated_out;
  oo.model = o.model;
  oo.reorder_window_s = o.reorder_window_s;
  PipelineOptions popt = loadPipelineOptions(oo);
  popt.moving_platform = site.platform && site.platform->moves();
  // As offline (offline.cpp): the merged-blob model judges site-frame motion.
  if (popt.moving_platform) popt.tracker.association.merge_distance_m = 0.0;
  if (popt.moving_platform && popt.tracker.lifecycle.recall_window_s < 0.0)
    popt.tracker.lifecycle.recall_window_s = popt.tracker.lifecycle.max_unseen_occluded_s;  // as offline
  TrackerPipeline pipe(site, popt);
  if (!o.quiet && !pipe.referenceNote().empty()) std::cerr << "laflector-tracker: " << pipe.referenceNote() << "\n";
  lcm::LCM lcm(o.lcm_url);
  if (!lcm.good()) throw InputError("cannot open LCM URL '" + o.lcm_url + "'");
  LiveResult result;
  std::vector<SensorHealth> health(site.sensors.size());
  LivePlatform plat;
  plat.lost.resize(site.sensors.size());
  plat.poor.resize(site.sensors.size());
  plat.moving.resize(site.sensors.size());
  if (site.platform) {
    // Live, the mounts are the site's poses (no static transforms on LCM).
    const sensors::OdometryLog none;
    plat.poser = std::make_unique<platform::PlatformPoser>(platform::resolveMounts(site, none),
                                                           platform::makeRecordingProvider(site, none));
    plat.odometry_channel = site.platform->odometry;
  } else {
    plat.watches.resize(site.sensors.size());
  }
  Handler handler(pipe, health, result, plat, lcm, o.quiet);
  for (const auto& s : site.sensors) {
    lcm.subscribe(s.channel, &Handler::onScan, &handler);
    lcm.subscribe(s.detectionsChannel(), &Handler::onDetections, &handler);
  }
  if (!plat.odometry_channel.empty()) lcm.subscribe(plat.odometry_channel, &Handler::onOdometry, &handler);
  std::unique_ptr<TracksCsvWriter> csv;
  if (!o.tracks_csv.empty()) csv = std::make_unique<TracksCsvWriter>(o.tracks_csv, false, 0);
  // When every sensor goes quiet the whole reorder window is released at
  // once (~25 updates per second of window per sensor). Published back to
  // back, LCM 1.3.1's UDP receivers (lcm-logger) drop most of such a burst,
  // so a released backlog goes out at most one message per kDrainGapUs.
  constexpr int64_t kDrainGapUs = 2000;
  bool draining = false;
  int64_t last_publish_us = 0;
  auto drain = [&] {
    draining = true;
    pipe.flush();
    draining = false;
  };
  pipe.on_update = [&](const UpdateEvent& ev) {
    if (draining) {
      const int64_t wait_us = last_publish_us + kDrainGapUs - wallUtime();
      if (wait_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(wait_us));
    }
    last_publish_us = wallUtime();
    const std::vector<uint8_t> buf = encodeTracks(ev.stamp_ns, ev.update_seq, *ev.tracks, site);
    lcm.publish("TRACKS", buf.data(), static_cast<unsigned int>(buf.size()));
    ++result.tracks_published;
    if (csv) csv->write(ev.stamp_ns, *ev.tracks, site);
  };
  pipe.on_bump = [&](const calibration::BumpEvent& e) {
    onBumpEvent(pipe, e, o.recalibrated_out, o.quiet);
    result.bump_events.push_back(e);
  };
  if (!o.quiet)
    std::cerr << "laflector-tracker: live on " << (o.lcm_url.empty() ? "the default LCM URL" : o.lcm_url) << ", "
              << site.sensors.size() << " sensors\n";

  const int64_t start_us = wallUtime();
  int64_t last_status_us = start_us;
  int64_t last_msg_us = start_us;
  int64_t seen_before = 0;
  const int64_t window_us = static_cast<int64_t>(o.reorder_window_s * 1e6);
  while (!(stop && stop->load())) {
    const int64_t now = wallUtime();
    if (o.duration_s > 0 && now - start_us >= static_cast<int64_t>(o.duration_s * 1e6)) break;
    lcm.handleTimeout(20);
    const int64_t seen = result.scans + result.detection_msgs;
    if (seen != seen_before) {
      seen_before = seen;
      last_msg_us = wallUtime();
    } else if (pipe.pending() > 0 && wallUtime() - last_msg_us > window_us) {
      drain();  // everyone went quiet: do not hold the last scans back
    }
    if (wallUtime() - last_status_us >= static_cast<int64_t>(o.status_period_s * 1e6)) {
      const int64_t t = wallUtime();
      const double period_s = (t - last_status_us) * 1e-6;
      last_status_us = t;
      for (std::size_t i = 0; i < site.sensors.size(); ++i) {
        SensorHealth& h = health[i];
        laflector_lcm::sensor_status_t st{};
        st.utime = t;
        st.sensor = site.sensors[i].name;
        const double since = h.last_wall_us < 0 ? -1.0 : (t - h.last_wall_us) * 1e-6;
        st.state = h.last_wall_us < 0 ? laflector_lcm::sensor_status_t::STATE_STARTING
                   : since > o.stale_after_s ? laflector_lcm::sensor_status_t::STATE_STALE
                                             : laflector_lcm::sensor_status_t::STATE_OK;
        const BumpGuard* guard = pipe.bumpGuard();
        const bool bumped = guard && guard->watch(static_cast<int>(i)).state() == calibration::BumpState::kBumped;
        if (bumped && st.state == laflector_lcm::sensor_status_t::STATE_OK)
          st.state = laflector_lcm::sensor_status_t::STATE_BUMPED;
        st.scan_rate_hz = h.scans_in_period / period_s;
        h.scans_in_period = 0;
        st.scans_total = h.scans_total;
        st.scans_dropped = h.dropped + pipe.counters()[i].dropped;
        st.beams_no_return = h.no_return;
        st.beams_invalid = h.invalid;
        st.reconnects = 0;
        st.seconds_since_last_scan = since;
        st.background_mismatch = guard ? guard->watch(static_cast<int>(i)).mismatch() : -1.0;
        st.last_error = h.last_error.empty() ? pipe.counters()[i].last_error : h.last_error;
        if (!plat.lost[i].empty() && st.state == laflector_lcm::sensor_status_t::STATE_OK) {
          st.state = laflector_lcm::sensor_status_t::STATE_LOST;
          st.last_error = plat.lost[i];
        }
        if (!plat.poor[i].empty() && st.state == laflector_lcm::sensor_status_t::STATE_OK) {
          st.state = laflector_lcm::sensor_status_t::STATE_POOR;
          st.last_error = plat.poor[i];
        }
        if (!plat.moving[i].empty() && st.state != laflector_lcm::sensor_status_t::STATE_STALE) {
          st.state = laflector_lcm::sensor_status_t::STATE_ERROR;
          st.last_error = plat.moving[i];
        }
        if (bumped) {
          // The newest bump event of this sensor says what is going on.
          for (auto it = result.bump_events.rbegin(); it != result.bump_events.rend(); ++it)
            if (it->sensor == static_cast<int>(i)) {
              st.last_error = it->message;
              break;
            }
        }
        lcm.publish(site.sensors[i].statusChannel(), &st);
        ++result.status_published;
      }
    }
  }
  drain();
  if (csv) csv->close();
  result.updates = pipe.updates();
  result.unique_tracks = pipe.tracker().stats().confirmed_ever;
  if (!o.quiet)
    std::cerr << "laflector-tracker: " << result.scans << " scans, " << result.detection_msgs
              << " detection messages, " << result.updates << " updates, " << result.unique_tracks << " tracks\n";
  return result;
}

}  // namespace laflector::tracker_app
