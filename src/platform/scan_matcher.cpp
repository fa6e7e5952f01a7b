#include "platform/scan_matcher.h"

#include <cmath>
#include <ctime>
#include <map>
#include <unordered_map>

#include "common/time.h"
#include "mrpt_module/client.h"

namespace laflector::platform {

namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

struct ScanMatchingPoseProvider::Impl {
  explicit Impl(const mrpt_module::IcpOptions& o) : icp(o) {}
  mrpt_module::Icp icp;
  struct Keyframe {
    geometry::Pose2 T_site_platform;
    std::vector<Eigen::Vector2d> points_site;
  };
  /// A cell of the persistent map: the point it was first seen at, in how
  /// many keyframes it was seen.
  struct Cell {
    float x = 0, y = 0;
    int hits = 0;
    int64_t last_keyframe = -1;
  };
  /// One local map per sensor: each sensor's scans are matched with its own
  /// keyframes and persistent map (two lasers' views of one scene, each
  /// matched with the other's, were seen to pull a platform half a metre apart).
  struct LocalMap {
    std::deque<Keyframe> keyframes;
    mrpt_module::PointMap local_map;
    bool map_dirty = true;
    std::optional<geometry::Pose2> last_keyframe_pose;
    std::unordered_map<uint64_t, Cell> cells;  ///< persistent map (map_cell_m > 0)
    int64_t keyframes_added = 0;
    void addKeyframe(Keyframe k, const ScanMatchingOptions& o);
    void rebuild(const ScanMatchingOptions& o);
  };
  std::map<int, LocalMap> maps;
};

namespace {
uint64_t cellKey(double x, double y, double cell_m) {
  const auto ix = static_cast<int64_t>(std::floor(x / cell_m)), iy = static_cast<int64_t>(std::floor(y / cell_m));
  return (static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32) | static_cast<uint32_t>(iy);
}
}  // namespace

void ScanMatchingPoseProvider::Impl::LocalMap::addKeyframe(Keyframe k, const ScanMatchingOptions& o) {
  const int64_t id = keyframes_added++;
  if (o.map_cell_m > 0.0) {
    for (const auto& p : k.points_site) {
      Cell& c = cells[cellKey(p.x(), p.y(), o.map_cell_m)];
      if (c.hits == 0) {
        c.x = static_cast<float>(p.x());
        c.y = static_cast<float>(p.y());
      }
      if (c.last_keyframe != id) {
        ++c.hits;
        c.last_keyframe = id;
      }
    }
    // Memory stays bounded by the area around the platform.
    if (id % 64 == 63) {
      const double r2 = o.map_keep_radius_m * o.map_keep_radius_m;
      const Eigen::Vector2d at = k.T_site_platform.translation();
      for (auto it = cells.begin(); it != cells.end();)
        it = (Eigen::Vector2d(it->second.x, it->second.y) - at).squaredNorm() > r2 ? cells.erase(it) : std::next(it);
    }
  }
  keyframes.push_back(std::move(k));
  while (static_cast<int>(keyframes.size()) > o.local_map_keyframes) keyframes.pop_front();
  map_dirty = true;
}

void ScanMatchingPoseProvider::Impl::LocalMap::rebuild(const ScanMatchingOptions& o) {
  if (!map_dirty) return;
  std::size_t n = 0;
  for (const auto& k : keyframes) n += k.points_site.size();
  std::vector<float> xy;
  xy.reserve(2 * (n + cells.size()));
  const bool persistent = o.map_cell_m > 0.0;
  if (persistent)
    for (const auto& [key, c] : cells)
      if (c.hits >= o.map_min_hits) {
        xy.push_back(c.x);
        xy.push_back(c.y);
      }
  for (const auto& k : keyframes)
    for (const auto& p : k.points_site) {
      if (persistent) {
        const auto it = cells.find(cellKey(p.x(), p.y(), o.map_cell_m));
        if (it != cells.end() && it->second.hits >= o.map_min_hits) continue;  // held by the map
      }
      xy.push_back(static_cast<float>(p.x()));
      xy.push_back(static_cast<float>(p.y()));
    }
  local_map.assign(xy);
  map_dirty = false;
}

ScanMatchingPoseProvider::ScanMatchingPoseProvider(ScanMatchingOptions options,
                                                   std::optional<geometry::Pose2> initial_pose,
                                                   std::unique_ptr<OdometryPoseProvider> odometry)
    : options_(options), odometry_(std::move(odometry)), initial_(initial_pose.value_or(geometry::Pose2())) {
  mrpt_module::IcpOptions o;
  o.levenberg_marquardt = false;  // icpClassic
  o.max_iterations = static_cast<unsigned>(options_.icp_max_iterations);
  o.threshold_dist = options_.icp_threshold_m;
  o.threshold_ang = 0.0;
  o.alfa = 0.5;
  o.smallest_threshold_dist = options_.icp_smallest_threshold_m;
  o.only_unique_robust = false;
  o.skip_cov_calculation = true;
  o.skip_quality_calculation = true;
  o.corresponding_points_decimation = 1;
  impl_ = std::make_unique<Impl>(o);
}

ScanMatchingPoseProvider::~ScanMatchingPoseProvider() = default;

std::string ScanMatchingPoseProvider::describe() const {
  return std::string("scan matching (MRPT ICP, scan to local map)") +
         (odometry_ ? " with " + odometry_->describe() + " as the prior" : ", constant-velocity prior");
}

void ScanMatchingPoseProvider::addOdometry(const sensors::OdometrySample& s) {
  if (odometry_) odometry_->addOdometry(s);
}

void ScanMatchingPoseProvider::addScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& mount) {
  const double cpu0 = threadCpuMs();
  MatchRecord rec;
  rec.stamp_ns = scan.stamp_ns;
  rec.sensor = sensor;
  if (!trajectory_.empty() && scan.stamp_ns < trajectory_.back().first) {
    skips_.skip("scan older than the last matched one", std::to_string(scan.stamp_ns) + " ns");
    return;
  }
  // Points in the platform frame, thinned.
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(scan.size());
  Eigen::Vector2d last(1e9, 1e9);
  const double sp2 = options_.point_spacing_m * options_.point_spacing_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.isReturn(i) || scan.ranges_m[i] > options_.max_range_m) continue;
    const Eigen::Vector2d p = mount * scan.point(i);
    if ((p - last).squaredNorm() < sp2) continue;
    pts.push_back(p);
    last = p;
  }
  // The prior.
  geometry::Pose2 prior = initial_;
  bool prior_from_odometry = false;
  const double step_s =
      trajectory_.empty() ? 0.0 : std::min(1.0, nsToSeconds(scan.stamp_ns - trajectory_.back().first));
  if (!trajectory_.empty()) {
    const auto& [t1, T1] = trajectory_.back();
    bool from_odometry = false;
    if (odometry_) {
      const PlatformPose a = odometry_->poseAt(t1), b = odometry_->poseAt(scan.stamp_ns);
      if (a.usable() && b.usable()) {
        prior = T1 * (a.T_site_platform.inverse() * b.T_site_platform);
        from_odometry = true;
        prior_from_odometry = true;
      }
    }
    if (!from_odometry) {
      // Constant velocity, measured over at least 50 ms (two sensors' scans
      // a millisecond apart would turn match noise into speed).
      const auto* older = static_cast<const std::pair<int64_t, geometry::Pose2>*>(nullptr);
      for (auto it = trajectory_.rbegin(); it != trajectory_.rend(); ++it)
        if (t1 - it->first >= secondsToNs(0.05)) {
          older = &*it;
          break;
        }
      prior = T1;
      if (older) {
        const double f = static_cast<double>(scan.stamp_ns - t1) / static_cast<double>(t1 - older->first);
        prior = T1 * interpolate(geometry::Pose2(), older->second.inverse() * T1, std::min(f, 1.5));
      }
    }
  } else if (odometry_) {
    // The first scan: the site pose wheel odometry gives (its initial_pose is this one's).
    const PlatformPose a = odometry_->poseAt(scan.stamp_ns);
    if (a.usable()) prior = a.T_site_platform;
  }
  geometry::Pose2 pose = prior;
  Impl::LocalMap& lm = impl_->maps[sensor];
  if (!lm.keyframes.empty() && static_cast<int>(pts.size()) >= options_.min_points) {
    lm.rebuild(options_);
    std::vector<float> xy;
    xy.reserve(2 * pts.size());
    for (const auto& p : pts) {
      xy.push_back(static_cast<float>(p.x()));
      xy.push_back(static_cast<float>(p.y()));
    }
    mrpt_module::PointMap cur;
    cur.assign(xy);
    const mrpt_module::IcpResult info = impl_->icp.align(lm.local_map, cur, prior.x, prior.y, prior.yaw);
    const geometry::Pose2 est(info.x, info.y, info.phi);
    rec.goodness = info.goodness;
    rec.iterations = static_cast<int>(info.iterations);
    const geometry::Pose2 corr = prior.inverse() * est;
    const bool plausible = std::hypot(corr.x, corr.y) <= options_.max_correction_m &&
                           std::abs(corr.yaw) <= geometry::degToRad(options_.max_correction_deg);
    if (info.goodness >= options_.min_goodness && plausible) {
      pose = est;
      rec.matched = true;
      ++matched_;
    } else {
      ++rejected_;
      skips_.skip("scan match not trusted: the prior is used",
                  "goodness " + std::to_string(info.goodness) + (plausible ? "" : ", implausible correction"));
    }
  }
  // Keyframes.
  const auto& lk = lm.last_keyframe_pose;
  bool key = !lk || lm.keyframes.size() < 2;
  if (!key) {
    const geometry::Pose2 d = lk->inverse() * pose;
    key = std::hypot(d.x, d.y) >= options_.keyframe_distance_m ||
          std::abs(d.yaw) >= geometry::degToRad(options_.keyframe_angle_deg);
  }
  if (key && (rec.matched || lm.keyframes.size() < 2) && !pts.empty()) {
    Impl::Keyframe k;
    k.T_site_platform = pose;
    // The reference is densified along the surfaces (consecutive returns
    // closer than densify_gap_m joined every densify_step_m): point-to-point
    // ICP against a sparse reference is biased toward no motion along walls
    // (the new scan's points pair with the old points of the same beams).
    const geometry::Pose2 T = pose * mount;
    Eigen::Vector2d prev(1e9, 1e9);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!scan.isReturn(i) || scan.ranges_m[i] > options_.max_range_m) {
        prev = Eigen::Vector2d(1e9, 1e9);
        continue;
      }
      const Eigen::Vector2d q = T * scan.point(i);
      const double gap = (q - prev).norm();
      if (gap <= options_.densify_gap_m) {
        const int n = static_cast<int>(gap / options_.densify_step_m);
        for (int j = 1; j < n; ++j) k.points_site.push_back(prev + (q - prev) * (static_cast<double>(j) / n));
      }
      k.points_site.push_back(q);
      prev = q;
    }
    lm.addKeyframe(std::move(k), options_);
    lm.last_keyframe_pose = pose;
  }
  // How sure this step is, and whether the ego-motion is measured at all.
  if (first_ns_ == INT64_MIN) first_ns_ = scan.stamp_ns;
  if (rec.matched) last_trusted_ns_ = scan.stamp_ns;
  const double sm = options_.match_sigma_m, sa = geometry::degToRad(options_.match_sigma_deg);
  if (rec.matched || prior_from_odometry || trajectory_.empty()) {
    last_step_cov_ = Eigen::Vector3d(sm * sm, sm * sm, sa * sa).asDiagonal();
  } else {
    const double v = options_.prior_speed_sigma_mps * step_s;
    const double w = geometry::degToRad(options_.prior_turn_sigma_degps) * step_s;
    last_step_cov_ = Eigen::Vector3d(v * v + sm * sm, v * v + sm * sm, w * w + sa * sa).asDiagonal();
  }
  const int64_t since = scan.stamp_ns - (last_trusted_ns_ == INT64_MIN ? first_ns_ : last_trusted_ns_);
  poor_ = !odometry_ && since > secondsToNs(options_.poor_after_s);
  rec.poor = poor_;
  addQualitySecond(seconds_, scan.stamp_ns, rec.matched ? rec.goodness : 0.0, poor_);
  if (!trajectory_.empty() && trajectory_.back().first == scan.stamp_ns) trajectory_.back().second = pose;
  else trajectory_.emplace_back(scan.stamp_ns, pose);
  while (trajectory_.size() > 64) trajectory_.pop_front();
  rec.cpu_ms = threadCpuMs() - cpu0;
  records_.push_back(rec);
}

PlatformPose ScanMatchingPoseProvider::poseAt(int64_t t) {
  PlatformPose out;
  out.stamp_ns = t;
  if (!poseOnTrajectory(trajectory_, t, out)) return out;
  if (!records_.empty()) out.quality = records_.back().matched ? records_.back().goodness : 0.0;
  if (!trajectory_.empty() && t == trajectory_.back().first) out.step_covariance = last_step_cov_;
  if (poor_) out.status = PoseStatus::kPoor;
  return out;
}

}  // namespace laflector::platform
