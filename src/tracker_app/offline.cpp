#include "tracker_app/offline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "common/bounded_queue.h"
#include "common/error.h"
#include "common/progress.h"
#include "common/task_pool.h"
#include "common/time.h"
#include "platform/motion_watch.h"
#include "platform/platform_poses.h"
#include "sensors/site_resolver.h"
#include "tracker_app/bump_guard.h"
#include "tracker_app/prefetch_source.h"
#include "tracker_app/recalibrated_site.h"
#include "tracker_app/scan_history.h"
#include "tracker_app/track_output.h"
#include "tracking/fixed_lag_smoother.h"

namespace laflector::tracker_app {

namespace {

constexpr double kStaticMarginM = 0.12;

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
      continue;
    }
    o += c;
  }
  return o;
}

// Every published row of the run (confirmed and occluded), spilled to an
// unnamed temporary file as it is produced: the checks that need the end of
// the run (static structure as the evidence grid holds it by then, the
// picture) read them back, so memory does not grow with the recording.
class RowSpill {
 public:
  struct Row {
    int64_t stamp_ns;
    double x, y;
    int64_t id2;  ///< 2 * id + 1 when occluded
    int64_t id() const { return id2 >> 1; }
    bool occluded() const { return (id2 & 1) != 0; }
  };
  RowSpill() : f_(std::tmpfile()) {
    if (!f_) throw InputError("cannot create a temporary file for the run's track rows (is TMPDIR writable?)");
    buf_.reserve(kChunk);
  }
  ~RowSpill() { std::fclose(f_); }
  RowSpill(const RowSpill&) = delete;
  RowSpill& operator=(const RowSpill&) = delete;
  void add(int64_t stamp_ns, int64_t id, const Eigen::Vector2d& p, bool occluded) {
    buf_.push_back({stamp_ns, p.x(), p.y(), 2 * id + (occluded ? 1 : 0)});
    if (buf_.size() == kChunk) spill();
  }
  /// Calls fn(row) for every row, in the order they were added.
  template <typename Fn>
  void forEach(Fn&& fn) {
    spill();
    std::rewind(f_);
    std::vector<Row> chunk(kChunk);
    for (;;) {
      const std::size_t n = std::fread(chunk.data(), sizeof(Row), kChunk, f_);
      for (std::size_t i = 0; i < n; ++i) fn(chunk[i]);
      if (n < kChunk) break;
    }
    if (std::ferror(f_)) throw InputError("temporary file of the run's track rows: read failed");
    std::fseek(f_, 0, SEEK_END);
  }

 private:
  void spill() {
    if (buf_.empty()) return;
    if (std::fwrite(buf_.data(), sizeof(Row), buf_.size(), f_) != buf_.size())
      throw InputError("temporary file of the run's track rows: write failed (disk full?)");
    buf_.clear();
  }
  static constexpr std::size_t kChunk = 1 << 14;
  std::FILE* f_;
  std::vector<Row> buf_;
};

// Every sensor's learnt background surfaces by beam (as at the end of the
// run), for "on a learnt background surface" (the measure before the
// evidence grid): within kStaticMarginM along a sensor's beam.
class BackgroundSurfaces {
 public:
  BackgroundSurfaces(const TrackerPipeline& pipe, const std::vector<geometry::Pose2>& poses) {
    for (std::size_t s = 0; s < poses.size(); ++s) {
      const auto* det = pipe.detector(static_cast<int>(s));
      const auto* bg = det ? det->background() : nullptr;
      if (!bg || bg->beams() < 2 || bg->angleIncrementRad() == 0.0f) continue;
      Sensor x;
      x.T_inv = poses[s].inverse();
      x.c = std::cos(x.T_inv.yaw);  // Pose2::operator* takes them per call
      x.s = std::sin(x.T_inv.yaw);
      x.angle_min = bg->angleMinRad();
      x.increment = bg->angleIncrementRad();
      x.beams = static_cast<int>(bg->beams());
      x.first.push_back(0);
      for (std::size_t b = 0; b < bg->beams(); ++b) {
        for (float r : bg->backgroundRanges(b)) {
          x.ranges.push_back(r);
          if (std::isfinite(r)) x.min_m = std::min(x.min_m, static_cast<double>(r)), x.max_m = std::max(x.max_m, static_cast<double>(r));
        }
        x.first.push_back(x.ranges.size());
      }
      sensors_.push_back(std::move(x));
    }
    near_ = Near(sensors_);
  }
  bool on(const Eigen::Vector2d& p_site) const {
    if (!near_.mayBeOn(p_site)) return false;
    for (const Sensor& x : sensors_) {
      // x.T_inv * p_site, as Pose2::operator* computes it.
      const Eigen::Vector2d p(x.T_inv.x + x.c * p_site.x() - x.s * p_site.y(),
                              x.T_inv.y + x.s * p_site.x() + x.c * p_site.y());
      const double rng = p.norm();
      // No surface of this sensor's within the margin: no beam to look at.
      if (!(rng > x.min_m - kStaticMarginM - 1e-6 && rng < x.max_m + kStaticMarginM + 1e-6)) continue;
      const int b = x.beamTowards(p);
      if (b < 0) continue;
      for (int k = std::max(0, b - 1); k <= std::min(x.beams - 1, b + 1); ++k)
        for (std::size_t j = x.first[k]; j < x.first[k + 1]; ++j)
          if (std::isfinite(x.ranges[j]) && std::abs(rng - x.ranges[j]) < kStaticMarginM) return true;
    }
    return false;
  }

 private:
  struct Sensor {
    geometry::Pose2 T_inv;
    double c = 1, s = 0;  ///< cos, sin of T_inv.yaw
    double min_m = std::numeric_limits<double>::infinity(), max_m = -std::numeric_limits<double>::infinity();
    float angle_min = 0, increment = 0;
    int beams = 0;
    std::vector<std::size_t> first;  ///< beam b's ranges: [first[b], first[b + 1])
    std::vector<float> ranges;
    // Beam towards sensor-frame point p; -1 outside.
    int beamTowards(const Eigen::Vector2d& p) const {
      const double a = std::atan2(p.y(), p.x());
      for (double k : {0.0, 2.0 * geometry::kPi, -2.0 * geometry::kPi}) {
        const double f = (a + k - angle_min) / increment;
        if (f >= -0.5 && f <= static_cast<double>(beams) - 0.5) return static_cast<int>(std::lround(f));
      }
      return -1;
    }
  };
  // Where on() can hold at all: a coarse site-frame grid marking every cell
  // within one cell of a point sampled (closer than a quarter cell apart)
  // over each surface's region (its beam +-1.5 beams, its range +-the
  // margin). Most rows, people in the open, are answered "no" by one look
  // instead of an atan2 per sensor; every other row gets the exact test.
  class Near {
   public:
    Near() = default;
    explicit Near(const std::vector<Sensor>& sensors) {
      std::vector<Eigen::Vector2d> pts;
      for (const Sensor& x : sensors) {
        const geometry::Pose2 T = x.T_inv.inverse();
        const double inc = std::abs(static_cast<double>(x.increment));
        for (int b = 0; b < x.beams; ++b) {
          const double a = static_cast<double>(x.angle_min) + b * static_cast<double>(x.increment);
          for (std::size_t j = x.first[b]; j < x.first[b + 1]; ++j) {
            const double r = x.ranges[j];
            if (!std::isfinite(r)) continue;
            const double r_out = r + kStaticMarginM;
            const int steps = std::max(2, static_cast<int>(std::ceil(3.0 * inc * r_out / (0.25 * kCellM))));
            // The sample directions by one rotation per step (a sine and a
            // cosine per surface, not per sample: their rounding is far
            // below a cell).
            const double t0 = a + T.yaw - 1.5 * inc, dt = 3.0 * inc / steps;  // site frame
            const double cd = std::cos(dt), sd = std::sin(dt);
            double c = std::cos(t0), sn = std::sin(t0);
            for (int i = 0; i <= steps; ++i) {
              for (double rr : {r - kStaticMarginM, r - 0.5 * kStaticMarginM, r, r + 0.5 * kStaticMarginM, r_out})
                if (rr >= 0) pts.emplace_back(T.x + rr * c, T.y + rr * sn);
              const double c1 = c * cd - sn * sd;
              sn = sn * cd + c * sd;
              c = c1;
            }
          }
        }
      }
      if (pts.empty()) return;
      x0_ = y0_ = std::numeric_limits<double>::infinity();
      double x1 = -x0_, y1 = -y0_;
      for (const auto& q : pts) x0_ = std::min(x0_, q.x()), y0_ = std::min(y0_, q.y()), x1 = std::max(x1, q.x()), y1 = std::max(y1, q.y());
      x0_ -= 2 * kCellM, y0_ -= 2 * kCellM;
      nx_ = static_cast<int>((x1 - x0_) / kCellM) + 3;
      ny_ = static_cast<int>((y1 - y0_) / kCellM) + 3;
      mark_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
      for (const auto& q : pts) {
        const int cx = static_cast<int>((q.x() - x0_) / kCellM), cy = static_cast<int>((q.y() - y0_) / kCellM);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) mark_[static_cast<std::size_t>(cy + dy) * nx_ + (cx + dx)] = 1;
      }
    }
    bool mayBeOn(const Eigen::Vector2d& p) const {
      if (mark_.empty()) return false;
      const double fx = (p.x() - x0_) / kCellM, fy = (p.y() - y0_) / kCellM;
      if (!(fx >= 0 && fy >= 0 && fx < nx_ && fy < ny_)) return false;
      return mark_[static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx)] != 0;
    }

   private:
    static constexpr double kCellM = 0.25;
    double x0_ = 0, y0_ = 0;
    int nx_ = 0, ny_ = 0;
    std::vector<uint8_t> mark_;
  };
  std::vector<Sensor> sensors_;
  Near near_;
};

// The output stage on a thread of its own: the tracker's updates (copied,
// in batches) are handed to `sink` there in the order they were made.
class StagedSink {
 public:
  using Sink = std::function<void(int64_t, int64_t, const std::vector<tracking::TrackView>&)>;
  /// `on_scan` (may be empty) gets each update's scan just before its tracks, on the writer's thread.
  explicit StagedSink(Sink sink, std::function<void(const PastScan&)> on_scan = {})
      : sink_(std::move(sink)), on_scan_(std::move(on_scan)), queue_(16) {
    batch_.reserve(kBatch);
    thread_ = std::thread([this] { run(); });
  }
  ~StagedSink() {
    queue_.close();
    if (thread_.joinable()) thread_.join();
  }
  StagedSink(const StagedSink&) = delete;
  StagedSink& operator=(const StagedSink&) = delete;
  void push(int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks, PastScan scan = {}) {
    batch_.push_back({stamp_ns, update_seq, tracks, std::move(scan)});
    if (batch_.size() >= kBatch) send();
  }
  /// Waits until everything pushed is written; rethrows the writer's error.
  void finish() {
    send();
    queue_.close();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  struct Update {
    int64_t stamp_ns, update_seq;
    std::vector<tracking::TrackView> tracks;
    PastScan scan;
  };
  static constexpr std::size_t kBatch = 32;
  void send() {
    if (batch_.empty()) return;
    if (!queue_.push(std::move(batch_))) {
      // The writer stopped on an error: say it now rather than after the whole recording.
      thread_.join();
      if (error_) std::rethrow_exception(error_);
      throw InputError("the output stage stopped");
    }
    batch_ = {};
    batch_.reserve(kBatch);
  }
  void run() {
    try {
      std::vector<Update> b;
      while (queue_.pop(b))
        for (const Update& u : b) {
          if (on_scan_) on_scan_(u.scan);
          sink_(u.stamp_ns, u.update_seq, u.tracks);
        }
    } catch (...) {
      error_ = std::current_exception();
      queue_.close();
    }
  }
  Sink sink_;
  std::function<void(const PastScan&)> on_scan_;
  BoundedQueue<std::vector<Update>> queue_;
  std::vector<Update> batch_;
  std::exception_ptr error_;
  std::thread thread_;
};

// Scans read ahead into a fixed set of buffers and handed to the pipeline
// in batches (off: threads 0, every scan goes its own way).
class ScanBatch {
 public:
  explicit ScanBatch(int threads) {
    if (threads < 2) return;
    pool_ = std::make_unique<TaskPool>(threads);
    held_.resize(kSize);
    batch_.reserve(kSize);
  }
  bool on() const { return pool_ != nullptr; }
  /// Where the next scan is read into: `own` when off.
  sensors::Scan& slot(sensors::Scan& own) { return on() ? held_[batch_.size()] : own; }
  /// Keeps the scan just read into slot() for sensor s; true: the batch is full.
  bool add(int s) {
    batch_.push_back({s, &held_[batch_.size()]});
    return batch_.size() == held_.size();
  }
  /// fn(scans, pool) on what is kept, then empty.
  template <typename Fn>
  void run(Fn&& fn) {
    if (!batch_.empty()) fn(batch_, *pool_);
    batch_.clear();
  }

 private:
  static constexpr std::size_t kSize = 256;
  std::unique_ptr<TaskPool> pool_;
  std::vector<sensors::Scan> held_;
  std::vector<TrackerPipeline::SensorScan> batch_;
};

struct Stay {
  double s = 0;
  int64_t track = -1;
  double from_s = 0;
  Eigen::Vector2d at{0, 0};
};

// Longest continuous stay of one confirmed track where on(p) holds, fed the
// confirmed rows in time order.
class LongestStay {
 public:
  template <typename On>
  void add(int64_t stamp_ns, int64_t id, const Eigen::Vector2d& p, On&& on) {
    if (id < 0) return;
    const auto k = static_cast<std::size_t>(id);
    if (!on(p)) {
      if (k < run_.size()) run_[k].on = false;
      return;
    }
    if (k >= run_.size()) run_.resize(std::max(k + 1, 2 * run_.size()));
    Run& x = run_[k];
    if (!x.on) x = {stamp_ns, stamp_ns, true};
    x.last = stamp_ns;
    const double d = nsToSeconds(x.last - x.start);
    if (d > best_.s) best_ = {d, id, nsToSeconds(x.start), p};
  }
  const Stay& best() const { return best_; }

 private:
  struct Run {
    int64_t start = 0, last = 0;
    bool on = false;  ///< the track's current run is on it
  };
  Stay best_;
  std::vector<Run> run_;  // by track id (ids count up from 1)
};

// Static structure is what the site's evidence grid holds as static (by the
// end of the run); the stay on learnt background surfaces is kept beside it.
void staticStructureCheck(const TrackerPipeline& pipe, const mapping::EvidenceGrid& grid, RowSpill& rows,
                          OfflineResult& r) {
  const BackgroundSurfaces surfaces(pipe, site::sensorPoses(pipe.site()));
  LongestStay on_static, on_background;
  rows.forEach([&](const RowSpill::Row& row) {
    if (row.occluded()) return;  // a prediction: not checked against static structure
    const Eigen::Vector2d p(row.x, row.y);
    on_static.add(row.stamp_ns, row.id(), p, [&](const Eigen::Vector2d& q) { return grid.isStatic(q); });
    on_background.add(row.stamp_ns, row.id(), p, [&](const Eigen::Vector2d& q) { return surfaces.on(q); });
  });
  const Stay& st = on_static.best();
  r.max_on_static_s = st.s;
  r.max_on_static_track = st.track;
  r.max_on_static_from_s = st.from_s;
  r.max_on_static_at_m = st.at;
  r.max_on_background_s = on_background.best().s;
  r.evidence_static_cells = grid.staticCells();
}

}  // namespace

PipelineOptions loadPipelineOptions(const OfflineOptions& o) {
  PipelineOptions p;
  if (!o.options_path.empty()) p.tracker = tracking::loadTrackerOptions(o.options_path);
  if (!o.detector_options_path.empty()) p.detector = detection::DetectorOptions::fromYaml(o.detector_options_path);
  if (!o.model.empty()) p.tracker.motion.model = tracking::parseMotionModel(o.model, "--model");
  if (!(o.reorder_window_s >= 0.0)) throw ConfigError("--reorder-window must be >= 0");
  p.reorder_window_s = o.reorder_window_s;
  p.background_dir = o.background_dir;
  p.reference_dir = o.reference_dir;
  p.use_reference = o.use_reference;
  if (!o.bump_options_path.empty()) p.bump = calibration::BumpWatchOptions::fromYaml(o.bump_options_path);
  if (o.auto_recalibrate) p.bump.auto_recalibrate = true;
  p.bump_reference_dir = o.bump_reference_dir;
  p.bump_check = o.bump_check;
  return p;
}

OfflineResult runOffline(const site::Site& site, const SourceFactory& open, const OfflineOptions& o,
                         const sensors::OdometryLog* odometry) {
  const auto wall0 = std::chrono::steady_clock::now();
  PipelineOptions popt = loadPipelineOptions(o);
  // A platform: each scan's sensor pose = platform pose at its stamp * mount.
  const sensors::OdometryLog no_odometry;
  const sensors::OdometryLog& odo = odometry ? *odometry : no_odometry;
  std::vector<std::string> mount_notes;
  std::vector<geometry::Pose2> mounts;
  if (site.platform) {
    mounts = platform::resolveMounts(site, odo, &mount_notes);
    popt.moving_platform = site.platform->moves();
    // The swap repair (tracking/identity_repair.h) judges people's motion in
    // the site frame under constant velocity. On a moving platform that frame
    // is the ego-motion estimate, which carries no per-scan trust yet (an
    // unmatched scan keeps the prior pose with status ok: person_following_outdoor
    // 74 -> 88 identity changes with the repair): it abstains there.
    if (popt.moving_platform && popt.tracker.smoothing.swap_repair) {
      popt.tracker.smoothing.swap_repair = false;
      mount_notes.push_back("swap repair off: the sensors move, and the site-frame motion it judges is only as good as the ego-motion");
    }
    // The merged-blob model (association.merge_distance_m) likewise: robot run 2
    // MOTA 0.951 -> 0.932 and one false track with it.
    if (popt.moving_platform && popt.tracker.association.merge_distance_m > 0.0) {
      popt.tracker.association.merge_distance_m = 0.0;
      mount_notes.push_back("merged-blob association off: the sensors move");
    }
    // A person the moving sensor lost (missed, or out of its field of view
    // while the platform turned) keeps their identity for as long as an
    // unseen person may be held hidden (LifecycleOptions::recall_window_s).
    if (popt.moving_platform && popt.tracker.lifecycle.recall_window_s < 0.0)
      popt.tracker.lifecycle.recall_window_s = popt.tracker.lifecycle.max_unseen_occluded_s;
  } else if (!o.platform_poses_csv.empty()) {
    throw ConfigError("--platform-poses-csv: the site declares no platform (site key 'platform:')");
  }
  auto newPoser = [&]() -> std::unique_ptr<platform::PlatformPoser> {
    if (!site.platform) return nullptr;
    return std::make_unique<platform::PlatformPoser>(mounts, platform::makeRecordingProvider(site, odo));
  };
  std::unique_ptr<platform::PlatformPoser> poser = newPoser();
  // A static site: is one of its sensors moving? Its scans are then left
  // out (no tracks from it) and it is said once.
  std::vector<platform::MotionWatch> watches(site.platform ? 0 : site.sensors.size());
  std::vector<std::string> moving(site.sensors.size());
  auto isMoving = [&](int s, const sensors::Scan& scan) {
    if (watches.empty()) return false;
    if (!moving[s].empty()) return true;
    if (!watches[s].add(scan)) return false;
    moving[s] = platform::movingSensorMessage(site.sensors[s].name, watches[s]);
    std::cerr << "laflector-tracker: " << moving[s] << "\n";
    return true;
  };
  std::unique_ptr<platform::PlatformPosesCsv> poses_csv;
  std::vector<Eigen::Vector2d> platform_path;  // for the tracks PNG
  std::optional<geometry::Pose2> platform_last;
  if (!o.platform_poses_csv.empty()) poses_csv = std::make_unique<platform::PlatformPosesCsv>(o.platform_poses_csv);
  TrackerPipeline pipe(site, popt);
  OfflineResult r;
  r.platform_notes = mount_notes;
  if (poser) r.platform_source = poser->provider().describe();
  if (!o.quiet)
    for (const auto& n : mount_notes) std::cerr << "laflector-tracker: " << n << "\n";
  r.reference = pipe.referenceSource();
  if (!o.quiet && !pipe.referenceNote().empty()) std::cerr << "laflector-tracker: " << pipe.referenceNote() << "\n";
  std::unique_ptr<TracksCsvWriter> csv;
  if (!o.tracks_csv.empty()) csv = std::make_unique<TracksCsvWriter>(o.tracks_csv, o.include_coasting);
  std::unique_ptr<TracksLogWriter> lcmlog;
  if (!o.tracks_lcmlog.empty()) lcmlog = std::make_unique<TracksLogWriter>(o.tracks_lcmlog);
  RowSpill rows;
  // What the outputs get: every update, smoothed (default) or as tracked.
  auto emit = [&](int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks) {
    if (csv) csv->write(stamp_ns, tracks, site);
    if (lcmlog) lcmlog->write(stamp_ns, update_seq, tracks, site);
    int64_t confirmed = 0;
    for (const auto& t : tracks) {
      if (!tracking::isPublished(t.state)) continue;
      ++r.rows;
      if (o.keep_track_rows) r.track_rows.push_back({nsToSeconds(stamp_ns), t.id, t.x(0), t.x(1), t.x(2), t.x(3)});
      const bool occluded = t.state == tracking::TrackState::kOccluded;
      rows.add(stamp_ns, t.id, t.x.head<2>(), occluded);
      if (occluded) {
        ++r.occluded_rows;
        continue;  // a prediction: neither counted as seen nor checked against static structure
      }
      ++confirmed;
    }
    r.max_concurrent = std::max(r.max_concurrent, confirmed);
  };
  std::unique_ptr<tracking::FixedLagSmoother> smoother;
  // The smoother's hidden rows are judged against the scans of their time
  // (FixedLagSmoother::setHiddenCheck), kept on the smoother's thread.
  std::unique_ptr<ScanHistory> history;
  if (o.smooth) {
    smoother = std::make_unique<tracking::FixedLagSmoother>(popt.tracker.smoothing, popt.tracker.motion, emit);
    history = std::make_unique<ScanHistory>(site::sensorPoses(site), popt.visibility,
                                            2.0 * popt.tracker.smoothing.lag_s + 1.0);
    smoother->setHiddenCheck([h = history.get()](int64_t t, const Eigen::Vector2d& p) { return h->seenThrough(t, p); });
  }
  auto sink = [&](int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks) {
    if (smoother) smoother->push(stamp_ns, update_seq, tracks);
    else emit(stamp_ns, update_seq, tracks);
  };
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // --threads >= 2: the recording is decoded ahead on a thread of its own
  // and the outputs (smoother, files, running counts) are written on
  // another, each stage in order: the same bytes as on one thread.
  std::unique_ptr<StagedSink> staged;
  std::function<void(const PastScan&)> on_scan;
  if (history) on_scan = [h = history.get()](const PastScan& p) { h->add(p); };
  if (threads >= 2) staged = std::make_unique<StagedSink>(sink, on_scan);
  pipe.on_update = [&](const UpdateEvent& ev) {
    if (staged) {
      staged->push(ev.stamp_ns, ev.update_seq, *ev.tracks, history ? ScanHistory::of(ev) : PastScan{});
    } else {
      if (on_scan) on_scan(ScanHistory::of(ev));
      sink(ev.stamp_ns, ev.update_seq, *ev.tracks);
    }
  };
  auto openSource = [&]() -> std::unique_ptr<sensors::ScanSource> {
    if (threads >= 2) return std::make_unique<PrefetchSource>(open());
    return open();
  };
  pipe.on_bump = [&](const calibration::BumpEvent& e) {
    onBumpEvent(pipe, e, o.recalibrated_out, o.quiet);
  };

  // Scans to sensors: the rule every app shares (sensors/site_resolver.h; a
  // one-sensor site takes the recording's scan topic whatever it is called).
  std::unique_ptr<sensors::ScanSource> source = openSource();
  sensors::SiteResolver resolver(site, *source, o.topics);
  if (!resolver.note().empty() && !o.quiet) std::cerr << "laflector-tracker: " << resolver.note() << "\n";
  auto sensorOf = [&](const sensors::Scan& scan) { return resolver.sensorFor(scan); };
  // Static structure is measured against the evidence grid: the pipeline's,
  // or (evidence off for tracking) one kept here from the same scans.
  std::unique_ptr<mapping::EvidenceGrid> own_grid;
  if (!pipe.evidence()) {
    mapping::EvidenceGridOptions eo = popt.detector.evidence;
    eo.enabled = true;
    own_grid = std::make_unique<mapping::EvidenceGrid>(eo);
  }
  const auto poses = site::sensorPoses(site);
  auto measureScan = [&](int s, const sensors::Scan& sc) {
    if (!own_grid || !sensors::checkScan(sc).empty()) return;
    const auto* det = pipe.detector(s);
    own_grid->insertScan(s, sc, site.platform ? pipe.site().sensors[s].poseOrIdentity() : poses[s],
                         det ? det->background() : nullptr);
  };
  sensors::Scan scan;
  // --threads >= 2 on a static site: the sensors' extraction side by side
  // (TrackerPipeline::warmUpScans, addScans), in batches of scans read ahead.
  ScanBatch batch(threads >= 2 && !poser && !own_grid ? threads : 0);
  auto warmUp = [&](const std::vector<TrackerPipeline::SensorScan>& b, TaskPool& pool) { pipe.warmUpScans(b, pool); };
  auto track = [&](const std::vector<TrackerPipeline::SensorScan>& b, TaskPool& pool) { pipe.addScans(b, pool); };
  // Warm-up pass: backgrounds from the start of the recording.
  if (o.warmup_s > 0.0 && popt.detector.use_background) {
    bool first = true;
    int64_t t0 = 0;
    while (source->next(batch.slot(scan))) {
      const sensors::Scan& sc = batch.slot(scan);
      if (first) t0 = sc.stamp_ns;
      first = false;
      if (std::isfinite(o.warmup_s) && sc.stamp_ns - t0 > secondsToNs(o.warmup_s)) break;
      const int s = sensorOf(sc);
      if (s >= 0 && !isMoving(s, sc)) {
        if (batch.on()) {
          if (batch.add(s)) batch.run(warmUp);
          continue;
        }
        if (poser) {
          const auto T = poser->place(s, scan);
          if (!T) continue;
          pipe.setSensorPose(s, *T);
          const platform::PlatformPose& pp = poser->last();
          pipe.setPlatformMotion(s, pp.T_site_platform, pp.step_covariance, pp.status != platform::PoseStatus::kPoor);
        }
        pipe.warmUp(s, scan);
        measureScan(s, scan);
      }
    }
    batch.run(warmUp);
    source.reset();  // one recording open at a time
    source = openSource();
    poser = newPoser();  // the tracking pass reads the scans again from the start
    for (auto& w : watches) w = platform::MotionWatch();  // (verdicts in `moving` stay)
  }
  platform::EgoMotionWatch ego;
  std::vector<std::string> fed_topic(site.sensors.size());
  Progress progress("laflector-tracker", 1000, o.progress && !o.quiet);
  int64_t first_ns = 0, last_ns = 0;
  bool any = false;
  SkipCounter topic_skips("laflector-tracker", o.quiet ? 0 : 3);
  while (source->next(batch.slot(scan))) {
    const sensors::Scan& sc = batch.slot(scan);
    const int s = sensorOf(sc);
    if (s < 0) {
      topic_skips.skip("topic not in the site", sc.topic);
      continue;
    }
    if (isMoving(s, sc)) {
      topic_skips.skip("scan of a moving sensor (static site)", site.sensors[s].name);
      continue;
    }
    if (batch.on()) {
      if (fed_topic[s].empty()) fed_topic[s] = sc.topic;
      if (!any) first_ns = sc.stamp_ns;
      any = true;
      first_ns = std::min(first_ns, sc.stamp_ns);
      last_ns = std::max(last_ns, sc.stamp_ns);
      if (batch.add(s)) batch.run(track);
      const double f = source->progress();
      if (f >= 0) progress.update(static_cast<int64_t>(f * 1000));
      if (f >= 0 && o.on_progress) o.on_progress(f);
      continue;
    }
    if (poser) {
      const auto T = poser->place(s, scan);
      if (!T) {
        topic_skips.skip("no platform pose at the scan's stamp", scan.topic + " at " + std::to_string(scan.stamp_ns) + " ns");
        continue;
      }
      pipe.setSensorPose(s, *T);
      const platform::PlatformPose& pp = poser->last();
      pipe.setPlatformMotion(s, pp.T_site_platform, pp.step_covariance, pp.status != platform::PoseStatus::kPoor);
      // Poor ego-motion is said (the first few changes; all are counted).
      const std::string say = ego.add(pp);
      if (!say.empty() && !o.quiet && ego.poorSpells() <= 3) std::cerr << "laflector-tracker: " << say << "\n";
      if (poses_csv) poses_csv->write(scan.stamp_ns, pp.T_site_platform);
      // The platform's path for the tracks PNG, a point per 5 cm travelled
      // (kept only when a PNG is asked for: it grows with the distance driven).
      if (!o.tracks_png.empty()) {
        const Eigen::Vector2d at = pp.T_site_platform.translation();
        if (platform_path.empty() || (at - platform_path.back()).squaredNorm() > 0.05 * 0.05) platform_path.push_back(at);
        platform_last = pp.T_site_platform;
      }
    }
    if (fed_topic[s].empty()) fed_topic[s] = scan.topic;
    if (!any) first_ns = scan.stamp_ns;
    any = true;
    first_ns = std::min(first_ns, scan.stamp_ns);
    last_ns = std::max(last_ns, scan.stamp_ns);
    pipe.addScan(s, scan);
    measureScan(s, scan);
    const double f = source->progress();
    if (f >= 0) progress.update(static_cast<int64_t>(f * 1000));
    if (f >= 0 && o.on_progress) o.on_progress(f);
  }
  batch.run(track);
  pipe.flush();
  if (staged) staged->finish();  // every update written (rethrows the writer's error)
  if (smoother) {
    smoother->flush();
    r.smoother_max_held = static_cast<int64_t>(smoother->maxHeld());
    r.smoother_dropped_hidden = smoother->droppedHidden();
    r.smoother_hidden_online = smoother->hiddenKeptOnline();
    r.smoother_dropped_tail = smoother->droppedTail();
    r.smoother_filled_births = smoother->birthsFilled();
    r.history_max_scans = static_cast<int64_t>(history->maxHeld());
    r.history_max_bytes = static_cast<int64_t>(history->maxBytes());
  }
  progress.finish();
  if (csv) csv->close();
  if (poses_csv) poses_csv->close();
  for (std::size_t i = 0; i < moving.size(); ++i)
    if (!moving[i].empty()) r.moving_sensors.push_back(moving[i]);
  if (poser) {
    r.platform_posed_scans = poser->placed();
    r.platform_no_pose_scans = poser->noPose();
    r.platform_poor_scans = ego.poorScans();
    r.platform_poor_spells = ego.poorSpells();
    r.platform_poor_s = ego.poorSeconds();
    if (const auto* q = poser->provider().qualitySeconds()) r.platform_quality = *q;
    if (ego.poorScans() > 0 && !o.quiet) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "laflector-tracker: ego-motion poor in %lld of %lld placed scans (%.1f s, %lld spells): the "
                    "platform pose there is a guess (summary JSON platform.quality_per_second)\n",
                    static_cast<long long>(ego.poorScans()), static_cast<long long>(poser->placed()), ego.poorSeconds(),
                    static_cast<long long>(ego.poorSpells()));
      std::cerr << line;
    }
  }

  r.updates = pipe.updates();
  r.unique_tracks = pipe.tracker().stats().confirmed_ever;
  r.static_support_lost = pipe.tracker().stats().static_support_lost;
  r.platform_recalled = pipe.tracker().stats().recalled;
  r.duration_s = any ? nsToSeconds(last_ns - first_ns) : 0.0;
  r.first_stamp_s = nsToSeconds(first_ns);
  for (std::size_t i = 0; i < site.sensors.size(); ++i) {
    const auto& c = pipe.counters()[i];
    SensorSummary summary;
    summary.name = site.sensors[i].name;
    summary.topic = fed_topic[i];
    summary.scans = c.scans;
    summary.detections = c.detections;
    summary.dropped = c.dropped;
    summary.reference = pipe.referencePath(static_cast<int>(i));
    r.sensors.push_back(std::move(summary));
    r.scans += c.scans;
    if (const BumpGuard* g = pipe.bumpGuard()) {
      SensorSummary& x = r.sensors.back();
      const auto& w = g->watch(static_cast<int>(i));
      x.bump_reference = g->referencePath(static_cast<int>(i));
      x.mismatch_mean = w.verdicts() > 0 ? w.sumMismatch() / static_cast<double>(w.verdicts()) : -1.0;
      x.mismatch_max = w.maxMismatch();
      x.bump_excluded = c.bump_excluded;
      x.bump_state = calibration::bumpStateName(w.state());
    }
  }
  if (const BumpGuard* g = pipe.bumpGuard()) r.bump_events = g->events();
  staticStructureCheck(pipe, own_grid ? *own_grid : *pipe.evidence(), rows, r);
  for (std::size_t s = 0; s < site.sensors.size(); ++s) {
    const auto* det = pipe.detector(static_cast<int>(s));
    const auto* bg = det ? det->background() : nullptr;
    if (!bg) continue;
    for (std::size_t b = 0; b < bg->beams(); ++b) {
      const float range = bg->nearestBackground(b);
      if (!std::isfinite(range)) continue;
      const double a = bg->angleMinRad() + static_cast<double>(b) * bg->angleIncrementRad();
      const geometry::Pose2 T = site.platform ? pipe.site().sensors[s].poseOrIdentity() : poses[s];
      r.background_points.push_back(T * Eigen::Vector2d(range * std::cos(a), range * std::sin(a)));
    }
  }
  std::string skips = source->skips().summary();
  if (topic_skips.total() > 0) skips += "; " + topic_skips.summary();
  if (pipe.skips().total() > 0) skips += "; " + pipe.skips().summary();
  r.skips = skips;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!o.tracks_png.empty()) {
    RenderOptions ro;
    // On a platform the learnt background rode with the sensors: the site
    // map's walls are drawn instead (if it has one), with the platform's path.
    std::vector<Eigen::Vector2d> map_points;
    if (site.platform) {
      ro.platform_path = std::move(platform_path);
      ro.platform_last = platform_last;
      if (const mapping::StaticMap* m = pipe.staticMap())
        for (int cy = 0; cy < m->sizeY(); ++cy)
          for (int cx = 0; cx < m->sizeX(); ++cx)
            if (m->cell(cx, cy) == mapping::CellState::kOccupied)
              map_points.emplace_back(m->xMin() + (cx + 0.5) * m->resolution(), m->yMin() + (cy + 0.5) * m->resolution());
    }
    renderTracksPng(
        o.tracks_png,
        [&](const std::function<void(const TrackRow&)>& fn) {
          rows.forEach([&](const RowSpill::Row& x) { fn({nsToSeconds(x.stamp_ns), x.id(), x.x, x.y, 0.0, 0.0}); });
        },
        site, site.platform ? map_points : r.background_points,
        std::to_string(r.unique_tracks) + " tracks, " + std::to_string(r.scans) + " scans", ro);
  }
  if (!o.summary_json.empty()) {
    std::ofstream js(o.summary_json);
    if (!js) throw InputError(o.summary_json + ": cannot create the summary JSON");
    js << summaryJson(r, o, popt);
    if (!js) throw InputError(o.summary_json + ": write failed");
  }
  if (!o.quiet)
    std::cerr << "laflector-tracker: " << r.scans << " scans, " << r.updates << " updates, " << r.unique_tracks
              << " tracks (max " << r.max_concurrent << " at once), " << r.wall_s << " s\n";
  return r;
}

std::string summaryJson(const OfflineResult& r, const OfflineOptions& o, const PipelineOptions& p) {
  std::ostringstream s;
  s.precision(10);
  s << "{\n"
    << "  \"unique_tracks\": " << r.unique_tracks << ",\n"
    << "  \"max_concurrent\": " << r.max_concurrent << ",\n"
    << "  \"scans\": " << r.scans << ",\n"
    << "  \"wall_s\": " << r.wall_s << ",\n"
    << "  \"updates\": " << r.updates << ",\n"
    << "  \"rows\": " << r.rows << ",\n"
    << "  \"occluded_rows\": " << r.occluded_rows << ",\n"
    << "  \"smoothed\": " << (o.smooth ? "true" : "false") << ",\n"
    << "  \"smoothing_lag_s\": " << p.tracker.smoothing.lag_s << ",\n"
    << "  \"smoother_max_held\": " << r.smoother_max_held << ",\n"
    << "  \"smoother_dropped_hidden\": " << r.smoother_dropped_hidden << ",\n"
    << "  \"smoother_hidden_online\": " << r.smoother_hidden_online << ",\n"
    << "  \"smoother_dropped_tail\": " << r.smoother_dropped_tail << ",\n"
    << "  \"smoother_filled_births\": " << r.smoother_filled_births << ",\n"
    << "  \"duration_s\": " << r.duration_s << ",\n"
    << "  \"scans_per_s\": " << (r.wall_s > 0 ? r.scans / r.wall_s : 0.0) << ",\n"
    << "  \"max_on_static_s\": " << r.max_on_static_s << ",\n"
    << "  \"max_on_static_track\": " << r.max_on_static_track << ",\n"
    << "  \"max_on_static_from_s\": " << r.max_on_static_from_s << ",\n"
    << "  \"max_on_static_at_m\": [" << r.max_on_static_at_m.x() << ", " << r.max_on_static_at_m.y() << "],\n"
    << "  \"max_on_background_s\": " << r.max_on_background_s << ",\n"
    << "  \"evidence_static_cells\": " << r.evidence_static_cells << ",\n"
    << "  \"static_support_lost\": " << r.static_support_lost << ",\n"
    << "  \"input\": \"" << jsonEscape(o.input) << "\",\n"
    << "  \"site\": \"" << jsonEscape(o.site_path) << "\",\n"
    << "  \"model\": \"" << tracking::motionModelName(p.tracker.motion.model) << "\",\n"
    << "  \"reorder_window_s\": " << p.reorder_window_s << ",\n"
    << "  \"warmup_s\": " << (std::isfinite(o.warmup_s) ? std::to_string(o.warmup_s) : std::string("\"all\"")) << ",\n"
    << "  \"options\": \"" << jsonEscape(o.options_path.empty() ? "built-in defaults" : o.options_path) << "\",\n"
    << "  \"reference\": \"" << jsonEscape(r.reference) << "\",\n"
    << "  \"skips\": \"" << jsonEscape(r.skips) << "\",\n";
  if (!r.moving_sensors.empty()) {
    s << "  \"moving_sensors\": [";
    for (std::size_t i = 0; i < r.moving_sensors.size(); ++i)
      s << (i ? ", " : "") << "\"" << jsonEscape(r.moving_sensors[i]) << "\"";
    s << "],\n";
  }
  if (!r.platform_source.empty()) {
    s << "  \"platform\": {\"pose_source\": \"" << jsonEscape(r.platform_source)
      << "\", \"posed_scans\": " << r.platform_posed_scans << ", \"no_pose_scans\": " << r.platform_no_pose_scans
      << ", \"ego_motion_poor_scans\": " << r.platform_poor_scans << ", \"ego_motion_poor_spells\": " << r.platform_poor_spells
      << ", \"ego_motion_poor_s\": " << r.platform_poor_s << ", \"identities_recalled\": " << r.platform_recalled
      << ", \"quality_per_second\": [";
    for (std::size_t i = 0; i < r.platform_quality.size(); ++i) {
      const auto& q = r.platform_quality[i];
      char b[96];
      std::snprintf(b, sizeof b, "%s{\"t\": %lld, \"quality\": %.3f, \"scans\": %d, \"state\": \"%s\"}", i ? ", " : "",
                    static_cast<long long>(q.second), q.quality, q.scans, q.lost ? "poor" : "ok");
      s << b;
    }
    s << "]"
      << ", \"notes\": [";
    for (std::size_t i = 0; i < r.platform_notes.size(); ++i)
      s << (i ? ", " : "") << "\"" << jsonEscape(r.platform_notes[i]) << "\"";
    s << "]},\n";
  }
  s << "  \"sensors\": [";
  for (std::size_t i = 0; i < r.sensors.size(); ++i) {
    const auto& x = r.sensors[i];
    s << (i ? ",\n" : "\n") << "    {\"name\": \"" << jsonEscape(x.name) << "\", \"topic\": \"" << jsonEscape(x.topic)
      << "\", \"scans\": " << x.scans << ", \"detections\": " << x.detections << ", \"dropped\": " << x.dropped
      << ", \"reference\": \"" << jsonEscape(x.reference) << "\", \"bump_reference\": \"" << jsonEscape(x.bump_reference) << "\", \"background_mismatch_mean\": "
      << x.mismatch_mean << ", \"background_mismatch_max\": " << x.mismatch_max
      << ", \"bump_excluded_scans\": " << x.bump_excluded << ", \"bump_state\": \""
      << (x.bump_state.empty() ? "off" : x.bump_state) << "\"}";
  }
  s << "\n  ],\n  \"bump_threshold\": " << p.bump.check.threshold << ",\n  \"bump_events\": [";
  for (std::size_t i = 0; i < r.bump_events.size(); ++i) {
    const auto& e = r.bump_events[i];
    char t[32];
    std::snprintf(t, sizeof t, "%.6f", nsToSeconds(e.stamp_ns));
    s << (i ? ",\n" : "\n") << "    {\"t\": " << t << ", \"sensor\": \"" << jsonEscape(e.sensor_name)
      << "\", \"event\": \"" << calibration::bumpEventName(e.kind) << "\", \"mismatch\": " << e.mismatch;
    if (e.kind == calibration::BumpEvent::Kind::kRecalibrated ||
        e.kind == calibration::BumpEvent::Kind::kRecalibrationFailed) {
      s << ", \"new_pose\": {\"x\": " << e.new_pose.x << ", \"y\": " << e.new_pose.y
        << ", \"yaw_deg\": " << geometry::radToDeg(e.new_pose.yaw) << "}, \"residual_rms_m\": " << e.residual_rms_m;
    }
    s << ", \"message\": \"" << jsonEscape(e.message) << "\"}";
  }
  s << (r.bump_events.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return s.str();
}

}  // namespace laflector::tracker_app
