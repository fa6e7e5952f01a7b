// laflector-view --live: the frames of view.cpp drawn from LCM traffic as it
// arrives. Scans come through sensors::LcmLiveSource (its receive thread,
// bounded queue); TRACKS, ZONE_COUNTS, STATUS_<name> and DETECTIONS_<name>
// are subscribed on the same LCM instance, so that one thread receives
// everything while the main thread draws. Memory is bounded: the newest scan
// and moving points per sensor, trails of at most kMaxTrailSamples samples
// spanning trail_s, and capped inboxes (oldest dropped and counted).
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/detections_t.hpp>
#include <laflector_lcm/odometry_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>
#include <laflector_lcm/tracks_t.hpp>
#include <laflector_lcm/zone_counts_t.hpp>

#include "common/error.h"
#include "common/progress.h"
#include "common/skip_counter.h"
#include "common/time.h"
#include "detection/lcm_detection_codec.h"
#include "sensors/lcm_odometry_codec.h"
#include "report/live.h"
#include "sensors/lcm_live_source.h"
#include "tracker_app/tracker_pipeline.h"
#include "view/view.h"
#include "view/view_output.h"

namespace laflector::view {
namespace {

constexpr std::size_t kMaxTrailSamples = 600;   // per track (60 s at 10 Hz)
constexpr std::size_t kMaxQueuedTracks = 512;   // TRACKS messages waiting for the main thread
volatile std::sig_atomic_t g_interrupted = 0;

/// One person of a TRACKS message or of the viewer's own tracker.
struct LiveTrack {
  int64_t id = 0;
  double x = 0, y = 0, vx = 0, vy = 0;
  bool occluded = false;
};

struct TracksMsg {
  double t_s = 0;
  std::vector<LiveTrack> tracks;
};

/// What the LCM thread hands over (everything but scans).
struct Inbox {
  std::mutex mutex;
  std::deque<TracksMsg> tracks;
  std::vector<std::optional<laflector_lcm::sensor_status_t>> status;  // newest per sensor
  std::vector<std::optional<detection::SensorDetections>> detections;  // newest per sensor
  std::optional<laflector_lcm::zone_counts_t> counts;
  std::vector<geometry::Pose2> platform;  // PLATFORM_POSE since the last hand-over
  int64_t messages = 0;  // non-scan messages accepted
  std::vector<std::pair<std::string, std::string>> skips;  // reason, detail
};

class Handler {
 public:
  Handler(const site::Site& site, Inbox& inbox) : site_(site), inbox_(inbox) {}

  void onTracks(const lcm::ReceiveBuffer*, const std::string& channel, const laflector_lcm::tracks_t* msg) {
    // The people the tracker reports, as laflector-report counts them.
    std::vector<report::TrackedPerson> people;
    const bool ok = report::trackedPeople(*msg, people);
    TracksMsg m;
    m.t_s = static_cast<double>(msg->utime) * 1e-6;
    for (const auto& p : people) m.tracks.push_back({p.id, p.x_m, p.y_m, p.vx_mps, p.vy_mps, p.occluded});
    std::lock_guard<std::mutex> lock(inbox_.mutex);
    if (!ok) {
      inbox_.skips.emplace_back("bad tracks_t", channel + ": ntracks does not match the array");
      return;
    }
    ++inbox_.messages;
    if (inbox_.tracks.size() >= kMaxQueuedTracks) {
      inbox_.tracks.pop_front();
      inbox_.skips.emplace_back("queue overflow", channel + ": viewer too slow, oldest TRACKS dropped");
    }
    inbox_.tracks.push_back(std::move(m));
  }

  void onStatus(const lcm::ReceiveBuffer*, const std::string& channel, const laflector_lcm::sensor_status_t* msg) {
    const int s = sensorOf(channel, &site::SensorConfig::statusChannel);
    std::lock_guard<std::mutex> lock(inbox_.mutex);
    if (s < 0) return;
    ++inbox_.messages;
    inbox_.status[static_cast<std::size_t>(s)] = *msg;
  }

  void onPlatformPose(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::odometry_t* msg) {
    if (!std::isfinite(msg->x) || !std::isfinite(msg->y) || !std::isfinite(msg->yaw)) return;
    std::lock_guard<std::mutex> lock(inbox_.mutex);
    ++inbox_.messages;
    if (inbox_.platform.size() < 4096) inbox_.platform.emplace_back(msg->x, msg->y, msg->yaw);
  }

  void onCounts(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::zone_counts_t* msg) {
    std::lock_guard<std::mutex> lock(inbox_.mutex);
    ++inbox_.messages;
    inbox_.counts = *msg;
  }

  void onDetections(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const int s = sensorOf(channel, &site::SensorConfig::detectionsChannel);
    if (s < 0) return;
    laflector_lcm::detections_t msg;
    detection::SensorDetections dets;
    std::string error;
    if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) error = "undecodable detections_t";
    else detection::fromLcm(msg, dets, error);
    std::lock_guard<std::mutex> lock(inbox_.mutex);
    if (!error.empty()) {
      inbox_.skips.emplace_back("bad detections_t", channel + ": " + error);
      return;
    }
    ++inbox_.messages;
    inbox_.detections[static_cast<std::size_t>(s)] = std::move(dets);
  }

 private:
  int sensorOf(const std::string& channel, std::string (site::SensorConfig::*name)() const) const {
    for (std::size_t i = 0; i < site_.sensors.size(); ++i)
      if ((site_.sensors[i].*name)() == channel) return static_cast<int>(i);
    return -1;
  }
  const site::Site& site_;
  Inbox& inbox_;
};

std::string stateName(int state) {
  switch (state) {
    case laflector_lcm::sensor_status_t::STATE_STARTING: return "STARTING";
    case laflector_lcm::sensor_status_t::STATE_OK: return "";
    case laflector_lcm::sensor_status_t::STATE_STALE: return "STALE";
    case laflector_lcm::sensor_status_t::STATE_ERROR: return "ERROR";
    case laflector_lcm::sensor_status_t::STATE_ENDED: return "ENDED";
    case laflector_lcm::sensor_status_t::STATE_BUMPED: return "BUMPED";  // the tracker leaves it out
    case laflector_lcm::sensor_status_t::STATE_LOST: return "LOST";      // its platform has no pose: left out
    case laflector_lcm::sensor_status_t::STATE_POOR: return "POOR";      // its platform's ego-motion is a guess
    default: return "state " + std::to_string(state);
  }
}

std::string clockText(double t_s) {
  const auto secs = static_cast<std::time_t>(std::floor(t_s));
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char b[64];
  std::snprintf(b, sizeof b, "live  %02d:%02d:%04.1f UTC", tm.tm_hour, tm.tm_min,
                tm.tm_sec + (t_s - std::floor(t_s)));
  return b;
}

/// --live-tracker: whose tracks are shown.
enum class LiveTracker {
  kAuto,    ///< TRACKS while they come, else the viewer's tracker
  kAlways,  ///< the viewer's tracker
  kNever,   ///< TRACKS only
};

LiveTracker liveTracker(const std::string& name) {
  if (name == "auto") return LiveTracker::kAuto;
  if (name == "always") return LiveTracker::kAlways;
  if (name == "never") return LiveTracker::kNever;
  throw ConfigError("--live-tracker must be auto, always or never (not '" + name + "')");
}

/// The newest of everything, and the trails: what a frame is drawn from.
class LiveState {
 public:
  LiveState(const site::Site& site, const RenderJob& job)
      : site_(site), job_(job), poses_(site::sensorPoses(site)), sensors_(site.sensors.size()),
        counter_(std::make_unique<analytics::LiveCounter>(site)) {}

  struct Sensor {
    sensors::Scan scan;
    bool has_scan = false;
    int64_t data_wall_us = -1;  // newest scan or detections
    std::vector<Eigen::Vector2d> moving;  // site frame, of the newest scan/detections
    std::optional<laflector_lcm::sensor_status_t> status;
    int64_t status_wall_us = -1;
  };

  void addScan(int s, sensors::Scan&& scan, const tracker_app::TrackerPipeline* pipe, int64_t now_us) {
    Sensor& st = sensors_[static_cast<std::size_t>(s)];
    st.data_wall_us = now_us;
    st.moving.clear();
    if (pipe) {
      if (const auto* det = pipe->detector(s)) {
        const auto& T = poses_[static_cast<std::size_t>(s)];
        for (const auto& p : det->movingPoints()) st.moving.push_back(T * p);
      }
    }
    st.scan = std::move(scan);
    st.has_scan = true;
    newest_stamp_s_ = std::max(newest_stamp_s_, nsToSeconds(st.scan.stamp_ns));
  }

  void addDetections(int s, const detection::SensorDetections& d, int64_t now_us) {
    Sensor& st = sensors_[static_cast<std::size_t>(s)];
    // Raw scans carry the moving points; detections stand in for them when
    // a node sends only detections.
    if (st.has_scan && now_us - st.data_wall_us < secondsToUs(job_.stale_after_s)) return;
    st.data_wall_us = now_us;
    st.moving.clear();
    const auto& T = poses_[static_cast<std::size_t>(s)];
    for (const auto& det : d.detections) st.moving.push_back(T * det.position_m);
    newest_stamp_s_ = std::max(newest_stamp_s_, nsToSeconds(d.stamp_ns));
  }

  /// A platform pose (PLATFORM_POSE): the newest is drawn, the last 3000 as its path.
  void addPlatformPose(const geometry::Pose2& p) {
    platform_ = p;
    if (platform_path_.empty() || (platform_path_.back() - p.translation()).norm() > 0.02)
      platform_path_.push_back(p.translation());
    if (platform_path_.size() > 3000) platform_path_.pop_front();
  }

  void setStatus(int s, const laflector_lcm::sensor_status_t& msg, int64_t now_us) {
    sensors_[static_cast<std::size_t>(s)].status = msg;
    sensors_[static_cast<std::size_t>(s)].status_wall_us = now_us;
  }

  void setCounts(const laflector_lcm::zone_counts_t& c, int64_t now_us) {
    // Only counts of this site's zones and lines (same names, same order).
    if (c.zone.size() != site_.zones.size() || c.line.size() != site_.lines.size() ||
        c.count.size() != c.zone.size() || c.entries.size() != c.line.size() || c.exits.size() != c.line.size())
      return;
    for (std::size_t z = 0; z < site_.zones.size(); ++z)
      if (c.zone[z] != site_.zones[z].name) return;
    for (std::size_t l = 0; l < site_.lines.size(); ++l)
      if (c.line[l] != site_.lines[l].name) return;
    remote_counts_.t_s = static_cast<double>(c.utime) * 1e-6;
    remote_counts_.people_total = c.people_total;
    remote_counts_.zone_counts.assign(c.count.begin(), c.count.end());
    remote_counts_.line_entries.assign(c.entries.begin(), c.entries.end());
    remote_counts_.line_exits.assign(c.exits.begin(), c.exits.end());
    remote_counts_wall_us_ = now_us;
  }

  /// One update of the tracks shown (TRACKS message or the viewer's tracker).
  void applyTracks(double t_s, const std::vector<LiveTrack>& tracks, int64_t now_us) {
    tracks_wall_us_ = now_us;
    tracks_t_s_ = t_s;
    newest_stamp_s_ = std::max(newest_stamp_s_, t_s);
    current_ = tracks;
    if (csv_) {
      // The standardized trajectory CSV (analytics/export.h), written as it comes.
      char row[160];
      for (const auto& tr : tracks) {
        std::snprintf(row, sizeof row, "%.6f,%lld,%.4f,%.4f,%.4f,%.4f\n", t_s, static_cast<long long>(tr.id), tr.x,
                      tr.y, tr.vx, tr.vy);
        *csv_ << row;
      }
    }
    std::vector<analytics::LivePerson> people;
    for (const auto& tr : tracks) {
      auto& h = history_[tr.id];
      if (h.empty() || t_s > h.back().t_s) h.push_back({t_s, tr.x, tr.y, tr.vx, tr.vy});
      while (h.size() > kMaxTrailSamples || (!h.empty() && h.front().t_s < t_s - job_.view.trail_s)) h.pop_front();
      people.push_back({tr.id, tr.x, tr.y});
    }
    // Tracks gone for longer than a trail are forgotten.
    for (auto it = history_.begin(); it != history_.end();) {
      if (it->second.empty() || it->second.back().t_s < t_s - job_.view.trail_s) it = history_.erase(it);
      else ++it;
    }
    counter_->update(t_s, people);
  }

  /// Forgets the tracks (the source of tracks changed: ids differ).
  void resetTracks() {
    current_.clear();
    history_.clear();
    counter_ = std::make_unique<analytics::LiveCounter>(site_);
  }

  Frame frame(int64_t now_us, bool remote_tracks) const {
    Frame f;
    f.sensor_state.assign(site_.sensors.size(), "");
    const int64_t stale_us = secondsToUs(job_.stale_after_s);
    for (std::size_t i = 0; i < sensors_.size(); ++i) {
      const Sensor& st = sensors_[i];
      std::string state;
      if (st.status && now_us - st.status_wall_us < 3 * stale_us + secondsToUs(2.0)) state = stateName(st.status->state);
      if (st.data_wall_us < 0) {
        if (state.empty()) state = "no data";
      } else if (now_us - st.data_wall_us > stale_us && state.empty()) {
        state = "STALE";
      }
      f.sensor_state[i] = state;
      if (st.has_scan) f.scans.push_back({static_cast<int>(i), &st.scan, !state.empty()});
      if (state.empty()) f.moving.insert(f.moving.end(), st.moving.begin(), st.moving.end());
    }
    // Tracks of an update that is not older than the timeout (a tracker
    // that went away leaves no frozen people behind).
    if (tracks_wall_us_ >= 0 && now_us - tracks_wall_us_ <= secondsToUs(job_.tracks_timeout_s)) {
      for (const auto& tr : current_) {
        TrackAt a;
        a.id = tr.id;
        a.p = {tr.x, tr.y};
        a.v = {tr.vx, tr.vy};
        a.occluded = tr.occluded;
        if (job_.view.trails) {
          const auto it = history_.find(tr.id);
          if (it != history_.end())
            for (const auto& s : it->second) a.trail.emplace_back(s.x_m, s.y_m);
          if (a.trail.empty() || a.trail.back() != a.p) a.trail.push_back(a.p);
        }
        f.tracks.push_back(std::move(a));
      }
    }
    const bool remote_counts = remote_counts_wall_us_ >= 0 && now_us - remote_counts_wall_us_ <= secondsToUs(2.0);
    f.counts = remote_counts ? remote_counts_ : counter_->counts();
    if (f.counts.zone_counts.size() != site_.zones.size()) f.counts.zone_counts.assign(site_.zones.size(), 0);
    if (f.counts.line_entries.size() != site_.lines.size()) f.counts.line_entries.assign(site_.lines.size(), 0);
    if (f.counts.line_exits.size() != site_.lines.size()) f.counts.line_exits.assign(site_.lines.size(), 0);
    if (!remote_counts) f.counts.people_total = static_cast<int>(f.tracks.size());
    f.time_text = newest_stamp_s_ > 0 ? clockText(newest_stamp_s_) : "live: waiting for data";
    f.tracks_source = remote_tracks ? "tracks: TRACKS (laflector-tracker)" : "tracks: the viewer's tracker";
    if (remote_counts) f.status_lines.push_back("counts: ZONE_COUNTS");
    f.platform = platform_;
    f.platform_path.assign(platform_path_.begin(), platform_path_.end());
    return f;
  }

  const std::vector<Sensor>& sensors() const { return sensors_; }
  /// T_site_sensor of every site sensor.
  const std::vector<geometry::Pose2>& poses() const { return poses_; }
  std::vector<Eigen::Vector2d> trackPositions() const {
    std::vector<Eigen::Vector2d> out;
    for (const auto& tr : current_) out.emplace_back(tr.x, tr.y);
    return out;
  }
  /// Every applied update is appended to this CSV (t,track_id,x,y,vx,vy).
  void setCsv(std::ostream* csv) { csv_ = csv; }
  /// Stamp of the update whose tracks are shown [s] (0 before any).
  double tracksTime() const { return tracks_t_s_; }

 private:
  static int64_t secondsToUs(double s) { return static_cast<int64_t>(s * 1e6); }
  const site::Site& site_;
  const RenderJob& job_;
  std::vector<geometry::Pose2> poses_;
  std::vector<Sensor> sensors_;
  std::optional<geometry::Pose2> platform_;
  std::deque<Eigen::Vector2d> platform_path_;
  std::vector<LiveTrack> current_;
  std::map<int64_t, std::deque<analytics::TrackSample>> history_;
  int64_t tracks_wall_us_ = -1;
  std::unique_ptr<analytics::LiveCounter> counter_;
  analytics::LiveCounts remote_counts_;
  int64_t remote_counts_wall_us_ = -1;
  double newest_stamp_s_ = 0, tracks_t_s_ = 0;
  std::ostream* csv_ = nullptr;
};

}  // namespace

RenderResult runLiveView(const RenderJob& job) {
  const LiveTracker mode = liveTracker(job.live_tracker);
  if (!job.input.empty()) throw ConfigError("give either --input (a recording) or --live, not both");
  if (!job.bounds_m.empty() && (job.bounds_m.size() != 4 || !(job.bounds_m[2] > job.bounds_m[0]) ||
                                !(job.bounds_m[3] > job.bounds_m[1])))
    throw ConfigError("--bounds needs XMIN YMIN XMAX YMAX with XMAX > XMIN and YMAX > YMIN");
  const site::Site site = site::loadSite(job.site_path);
  if (site.sensors.empty()) throw ConfigError(job.site_path + ": no sensors to listen to");
  ViewOptions vo = job.view;
  vo.width_px += vo.width_px % 2;
  vo.height_px += vo.height_px % 2;

  auto lcm = std::make_shared<lcm::LCM>(job.lcm_url);
  if (!lcm->good()) throw InputError("cannot open LCM URL '" + job.lcm_url + "'");
  Inbox inbox;
  inbox.status.resize(site.sensors.size());
  inbox.detections.resize(site.sensors.size());
  Handler handler(site, inbox);
  // Subscribed before the source starts its receive thread, which then
  // dispatches these too (the instance is handled by that thread only).
  lcm->subscribe("TRACKS", &Handler::onTracks, &handler);
  lcm->subscribe("ZONE_COUNTS", &Handler::onCounts, &handler);
  if (site.platform) lcm->subscribe(sensors::kPlatformPoseChannel, &Handler::onPlatformPose, &handler);
  sensors::LcmLiveOptions so;
  so.url = job.lcm_url;
  for (const auto& s : site.sensors) {
    so.channels.push_back(s.channel);
    lcm->subscribe(s.statusChannel(), &Handler::onStatus, &handler);
    lcm->subscribe(s.detectionsChannel(), &Handler::onDetections, &handler);
  }
  so.idle_timeout_s = 0.002;  // next() returns soon when nothing is queued
  so.quiet = true;
  sensors::LcmLiveSource source(lcm, so);
  SkipCounter skips("live LCM");

  std::unique_ptr<tracker_app::TrackerPipeline> pipe;
  LiveState state(site, job);
  std::ofstream csv;
  if (!job.save_tracks.empty()) {
    createParentDirectory(job.save_tracks);
    csv.open(job.save_tracks);
    if (!csv) throw InputError(job.save_tracks + ": cannot write");
    csv << "t,track_id,x,y,vx,vy\n";
    state.setCsv(&csv);
  }
  RenderResult res;
  bool remote = mode != LiveTracker::kAlways;  // tracks from TRACKS (else the viewer's own)
  int64_t last_remote_us = -1, last_data_us = -1;  // newest TRACKS; newest scan or detections fed
  if (mode != LiveTracker::kNever) {
    pipe = std::make_unique<tracker_app::TrackerPipeline>(site, tracker_app::PipelineOptions{});
    pipe->on_update = [&](const tracker_app::UpdateEvent& ev) {
      ++res.local_updates;
      if (remote) return;
      std::vector<LiveTrack> tracks;
      for (const auto& t : *ev.tracks)
        if (tracking::isPublished(t.state))
          tracks.push_back({t.id, t.x(0), t.x(1), t.x(2), t.x(3), t.state == tracking::TrackState::kOccluded});
      state.applyTracks(nsToSeconds(ev.stamp_ns), tracks, wallUtime());
    };
  }

  std::unique_ptr<Renderer> renderer;
  // Ctrl-C ends a live run like --duration does (the video is closed properly).
  g_interrupted = 0;
  const auto previous = std::signal(SIGINT, [](int) { g_interrupted = 1; });
  int64_t start_us = wallUtime();
  FrameSink out(job, vo, "space pause  t trails  w way-points  p points  q quit");
  const auto makeRenderer = [&] {
    plot::Bounds b;
    if (!job.bounds_m.empty()) {
      b = plot::Bounds{job.bounds_m[0], job.bounds_m[2], job.bounds_m[1], job.bounds_m[3], true};
    } else {
      std::vector<const sensors::Scan*> scans;
      std::vector<geometry::Pose2> poses;
      for (std::size_t i = 0; i < state.sensors().size(); ++i) {
        if (!state.sensors()[i].has_scan) continue;
        scans.push_back(&state.sensors()[i].scan);
        poses.push_back(state.poses()[i]);
      }
      b = viewBounds(site, scans, poses, state.trackPositions(), vo);
    }
    renderer = std::make_unique<Renderer>(site, b, vo);
    out.setToggles(renderer->options());
  };
  if (!job.bounds_m.empty()) makeRenderer();

  Progress progress("live", job.duration_s > 0 ? static_cast<int64_t>(job.duration_s * 10) : 0,
                    vo.progress && !job.window);
  // Listening (and the window is up): --duration counts from here.
  std::fprintf(stderr, "laflector-view: listening on %s, %zu sensors\n",
               job.lcm_url.empty() ? "the default LCM URL" : job.lcm_url.c_str(), site.sensors.size());
  start_us = wallUtime();
  const int64_t frame_us = static_cast<int64_t>(1e6 / vo.fps);
  int64_t next_frame_us = start_us;
  bool paused = false;
  cv::Mat frozen;
  int64_t scans = 0;
  std::vector<int64_t> warm_first_ns(site.sensors.size(), -1);  // per sensor: stamp of its first scan
  std::vector<int64_t> warm_newest_ns(site.sensors.size(), -1);  // and of its newest
  const int64_t warm_ns = secondsToNs(job.live_warmup_s);
  // The most any sensor that sent scans still has to learn [s] (0: none).
  const auto warmingLeftS = [&] {
    double left = 0.0;
    for (std::size_t i = 0; i < warm_first_ns.size(); ++i)
      if (warm_first_ns[i] >= 0 && warm_newest_ns[i] - warm_first_ns[i] < warm_ns)
        left = std::max(left, nsToSeconds(warm_first_ns[i] + warm_ns - warm_newest_ns[i]));
    return left;
  };
  while (true) {
    // Receive until the next frame is due.
    sensors::Scan scan;
    while (wallUtime() < next_frame_us && source.next(scan)) {
      const site::SensorConfig* cfg = site.findByChannel(scan.topic);  // topic = LCM channel
      if (!cfg) continue;
      const int k = static_cast<int>(cfg - site.sensors.data());
      ++scans;
      scan.sensor = site.sensors[static_cast<std::size_t>(k)].name;
      if (pipe) {
        // The first live_warmup_s of each sensor's scans teach the site
        // (background, evidence grid) without tracking, as the offline
        // warm-up pass does for a recording.
        int64_t& first = warm_first_ns[static_cast<std::size_t>(k)];
        if (first < 0) first = scan.stamp_ns;
        warm_newest_ns[static_cast<std::size_t>(k)] = scan.stamp_ns;
        if (scan.stamp_ns - first < warm_ns) {
          pipe->warmUp(k, scan);
        } else {
          pipe->addScan(k, scan);
        }
      }
      if (renderer && !renderer->hasSensorView(k))
        renderer->setSensorView(k, scan.fovRad(), scan.range_max_m);
      last_data_us = wallUtime();
      state.addScan(k, std::move(scan), pipe.get(), last_data_us);
    }
    {
      std::vector<std::pair<std::string, std::string>> sk;
      std::deque<TracksMsg> tracks;
      {
        std::lock_guard<std::mutex> lock(inbox.mutex);
        sk.swap(inbox.skips);
        tracks.swap(inbox.tracks);
        res.messages = inbox.messages;
        const int64_t t = wallUtime();
        for (std::size_t i = 0; i < site.sensors.size(); ++i) {
          if (inbox.status[i]) state.setStatus(static_cast<int>(i), *inbox.status[i], t);
          if (inbox.detections[i]) {
            if (pipe) pipe->addDetections(static_cast<int>(i), *inbox.detections[i]);
            state.addDetections(static_cast<int>(i), *inbox.detections[i], t);
            last_data_us = t;
          }
          inbox.status[i].reset();
          inbox.detections[i].reset();
        }
        if (inbox.counts) state.setCounts(*inbox.counts, t);
        for (const auto& p : inbox.platform) state.addPlatformPose(p);
        inbox.platform.clear();
        inbox.counts.reset();
      }
      for (const auto& [reason, detail] : sk) skips.skip(reason, detail);
      const int64_t t = wallUtime();
      if (!tracks.empty() && mode != LiveTracker::kAlways) {
        if (!remote) state.resetTracks();
        remote = true;
        last_remote_us = t;
      }
      if (mode != LiveTracker::kAlways)
        for (const auto& m : tracks) state.applyTracks(m.t_s, m.tracks, t);
      res.tracks_messages += static_cast<int64_t>(tracks.size());
      // auto: scans or detections keep coming but TRACKS do not -> the viewer tracks them itself.
      if (remote && pipe && mode == LiveTracker::kAuto &&
          last_data_us - (last_remote_us < 0 ? start_us : last_remote_us) >
              static_cast<int64_t>(job.tracks_timeout_s * 1e6)) {
        remote = false;
        state.resetTracks();
      }
    }
    if (pipe) {
      // Release what the reorder window holds once every sensor went quiet
      // for a window (as laflector-tracker --live does); until then the
      // window keeps scans of different sensors in stamp order.
      if (pipe->pending() > 0 && last_data_us >= 0 &&
          wallUtime() - last_data_us > static_cast<int64_t>(pipe->options().reorder_window_s * 1e6))
        pipe->flush();
    }
    res.messages += source.received();
    res.scans = scans;
    // The end (duration, Ctrl-C) draws one more frame first, so that the
    // last frame (--snapshot) shows everything applied (--save-tracks).
    const bool ending =
        (job.duration_s > 0 && wallUtime() - start_us >= static_cast<int64_t>(job.duration_s * 1e6)) || g_interrupted;
    if (!ending && wallUtime() < next_frame_us) continue;
    next_frame_us += frame_us;
    if (next_frame_us < wallUtime()) next_frame_us = wallUtime() + frame_us;  // drawing fell behind: skip
    if (!renderer) {
      bool all = true;
      for (const auto& s : state.sensors()) all &= s.has_scan;
      if (!all && !ending && wallUtime() - start_us < static_cast<int64_t>(job.warmup_s * 1e6)) continue;
      makeRenderer();
      std::vector<Renderer::SensorView> views;
      for (std::size_t i = 0; i < state.sensors().size(); ++i)
        if (state.sensors()[i].has_scan)
          views.push_back({static_cast<int>(i), state.sensors()[i].scan.fovRad(), state.sensors()[i].scan.range_max_m});
      renderer->setSensorViews(views);
    }
    cv::Mat img;
    if (paused) {
      img = frozen;
    } else {
      Frame f = state.frame(wallUtime(), remote);
      f.status_lines.insert(f.status_lines.begin(), std::to_string(scans) + " scans, " +
                                                        std::to_string(res.tracks_messages) + " TRACKS");
      if (const double left = pipe ? warmingLeftS() : 0.0; left > 0.0) {
        char line[96];
        std::snprintf(line, sizeof line, "viewer's tracker warming up: learning the site (%.1f s left)", left);
        f.status_lines.push_back(line);
        ++res.warmup_frames;
      }
      img = renderer->draw(f);
    }
    const ViewKey key = out.show(img);
    ++res.frames;
    progress.update((wallUtime() - start_us) / 100000);
    if (key == ViewKey::kQuit || ending) break;
    if (key == ViewKey::kPause) {
      paused = !paused;
      if (paused) {
        // The display freezes on this frame; receiving goes on.
        frozen = img.clone();
        FrameSink::markPaused(frozen);
      }
      std::fprintf(stderr, "laflector-view: %s at frame %lld after %lld messages (tracks of t=%.6f)\n",
                   paused ? "paused" : "resumed", static_cast<long long>(res.frames),
                   static_cast<long long>(res.messages), state.tracksTime());
    }
    if (job.exit_after_frames > 0 && res.frames >= job.exit_after_frames) break;
    if (out.closed()) break;
  }
  std::signal(SIGINT, previous);
  progress.finish();
  out.finish();
  res.tracks_computed = !remote;
  return res;
}

}  // namespace laflector::view
