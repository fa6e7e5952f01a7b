#include "platform/map_localizer.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/time.h"
#include "mrpt_module/client.h"

namespace laflector::platform {

namespace {
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
/// x, y of each point as floats (as CSimplePointsMap keeps them).
std::vector<float> toFloats(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<float> xy;
  xy.reserve(2 * pts.size());
  for (const auto& p : pts) {
    xy.push_back(static_cast<float>(p.x()));
    xy.push_back(static_cast<float>(p.y()));
  }
  return xy;
}
}  // namespace

struct MapLocalizationProvider::Impl {
  double x_min = 0, y_min = 0, res = 0.05;
  int nx = 0, ny = 0;
  cv::Mat dist;                              ///< CV_32F, metres to the nearest occupied cell; row = cy
  std::vector<Eigen::Vector2d> free_cells;   ///< candidate positions of the global search
  mrpt_module::PointMap map_points;          ///< occupied cell centres
  std::optional<mrpt_module::Icp> icp;

  float distanceAt(double x, double y) const {
    const int cx = static_cast<int>(std::floor((x - x_min) / res));
    const int cy = static_cast<int>(std::floor((y - y_min) / res));
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) return 1e3f;
    return dist.at<float>(cy, cx);
  }
};

MapLocalizationProvider::MapLocalizationProvider(const mapping::StaticMap& map, MapLocalizationOptions options,
                                                 std::optional<geometry::Pose2> initial_pose,
                                                 std::unique_ptr<PoseProvider> motion)
    : options_(options), impl_(std::make_unique<Impl>()), motion_(std::move(motion)), initial_(initial_pose) {
  // A given start pose is taken as found: a map that does not explain the
  // scans from there is LOST after lost_after_s, not searched for silently.
  found_ = initial_.has_value();
  Impl& m = *impl_;
  if (map.empty() || map.count(mapping::CellState::kOccupied) == 0)
    throw ConfigError("localization: the site map has no occupied cell to localize against");
  m.x_min = map.xMin();
  m.y_min = map.yMin();
  m.res = map.resolution();
  m.nx = map.sizeX();
  m.ny = map.sizeY();
  cv::Mat src(m.ny, m.nx, CV_8U, cv::Scalar(255));
  std::vector<float> occupied_xy;
  for (int cy = 0; cy < m.ny; ++cy)
    for (int cx = 0; cx < m.nx; ++cx)
      if (map.cell(cx, cy) == mapping::CellState::kOccupied) {
        src.at<uint8_t>(cy, cx) = 0;
        occupied_xy.push_back(static_cast<float>(m.x_min + (cx + 0.5) * m.res));
        occupied_xy.push_back(static_cast<float>(m.y_min + (cy + 0.5) * m.res));
      }
  m.map_points.assign(occupied_xy);
  cv::distanceTransform(src, m.dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  m.dist *= m.res;
  const bool has_free = map.count(mapping::CellState::kFree) > 0;
  const int step = std::max(1, static_cast<int>(std::lround(options_.global_step_m / m.res)));
  for (int cy = step / 2; cy < m.ny; cy += step)
    for (int cx = step / 2; cx < m.nx; cx += step) {
      const bool ok = has_free ? map.cell(cx, cy) == mapping::CellState::kFree : m.dist.at<float>(cy, cx) > 0.2f;
      if (ok && m.dist.at<float>(cy, cx) > 0.15f)
        m.free_cells.emplace_back(m.x_min + (cx + 0.5) * m.res, m.y_min + (cy + 0.5) * m.res);
    }
  mrpt_module::IcpOptions o;
  o.max_iterations = 60;
  o.threshold_dist = options_.icp_threshold_m;
  o.threshold_ang = 0.0;
  o.smallest_threshold_dist = 0.03;
  o.skip_cov_calculation = true;
  o.corresponding_points_decimation = 1;
  m.icp.emplace(o);
}

MapLocalizationProvider::~MapLocalizationProvider() = default;

std::string MapLocalizationProvider::describe() const {
  return std::string("localization in the site map (MRPT ICP against the map, global search when lost)") +
         (motion_ ? "; motion from " + motion_->describe() : "; constant-velocity motion");
}

void MapLocalizationProvider::addOdometry(const sensors::OdometrySample& s) {
  if (motion_) motion_->addOdometry(s);
}

double MapLocalizationProvider::quality(const std::vector<Eigen::Vector2d>& pts, const geometry::Pose2& T) const {
  if (pts.empty()) return 0.0;
  int hit = 0;
  for (const auto& p : pts) {
    const Eigen::Vector2d q = T * p;
    hit += impl_->distanceAt(q.x(), q.y()) <= options_.match_distance_m;
  }
  return static_cast<double>(hit) / static_cast<double>(pts.size());
}

std::pair<geometry::Pose2, double> MapLocalizationProvider::globalSearch(const std::vector<Eigen::Vector2d>& pts_in) const {
  const Impl& m = *impl_;
  // A coarse score on a thinned scan, every candidate position and heading.
  std::vector<Eigen::Vector2d> pts;
  const std::size_t stride = std::max<std::size_t>(1, pts_in.size() / 90);
  for (std::size_t i = 0; i < pts_in.size(); i += stride) pts.push_back(pts_in[i]);
  const int nyaw = std::max(8, static_cast<int>(std::lround(360.0 / options_.global_yaw_step_deg)));
  const double s2 = 2.0 * options_.match_distance_m * options_.match_distance_m;
  struct Cand {
    double score;
    geometry::Pose2 pose;
  };
  std::vector<Cand> best;
  std::vector<Eigen::Vector2d> rotated(pts.size());
  for (int k = 0; k < nyaw; ++k) {
    const double yaw = 2.0 * geometry::kPi * k / nyaw;
    const geometry::Pose2 R(0, 0, yaw);
    for (std::size_t i = 0; i < pts.size(); ++i) rotated[i] = R * pts[i];
    for (const auto& c : m.free_cells) {
      double score = 0;
      for (const auto& r : rotated) {
        const double d = m.distanceAt(c.x() + r.x(), c.y() + r.y());
        score += std::exp(-d * d / s2);
      }
      if (static_cast<int>(best.size()) < options_.global_refine || score > best.back().score) {
        best.push_back({score, geometry::Pose2(c.x(), c.y(), yaw)});
        std::sort(best.begin(), best.end(), [](const Cand& a, const Cand& b) { return a.score > b.score; });
        if (static_cast<int>(best.size()) > options_.global_refine) best.pop_back();
      }
    }
  }
  // The best candidates refined by ICP against the map; the best quality wins.
  mrpt_module::PointMap cur;
  cur.assign(toFloats(pts_in));
  std::pair<geometry::Pose2, double> out{geometry::Pose2(), -1.0};
  for (const auto& c : best) {
    const mrpt_module::IcpResult e = impl_->icp->align(impl_->map_points, cur, c.pose.x, c.pose.y, c.pose.yaw, false);
    const geometry::Pose2 est(e.x, e.y, e.phi);
    const double q = quality(pts_in, est);
    if (q > out.second) out = {est, q};
  }
  return out;
}

void MapLocalizationProvider::addScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& mount) {
  const double cpu0 = threadCpuMs();
  if (!trajectory_.empty() && scan.stamp_ns < trajectory_.back().first) {
    skips_.skip("scan older than the last localized one", std::to_string(scan.stamp_ns) + " ns");
    return;
  }
  if (motion_) motion_->addScan(sensor, scan, mount);
  // Returns in the platform frame, evenly thinned.
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (scan.isReturn(i)) pts.push_back(mount * scan.point(i));
  if (static_cast<int>(pts.size()) > options_.max_points) {
    std::vector<Eigen::Vector2d> thin;
    const double f = static_cast<double>(pts.size()) / options_.max_points;
    for (int k = 0; k < options_.max_points; ++k) thin.push_back(pts[static_cast<std::size_t>(k * f)]);
    pts.swap(thin);
  }
  // The prior: the motion since the last scan.
  std::optional<geometry::Pose2> prior;
  if (!trajectory_.empty()) {
    const auto& [t1, T1] = trajectory_.back();
    if (motion_) {
      const PlatformPose a = motion_->poseAt(t1), b = motion_->poseAt(scan.stamp_ns);
      if (a.usable() && b.usable()) prior = T1 * (a.T_site_platform.inverse() * b.T_site_platform);
    }
    if (!prior && trajectory_.size() >= 2) {
      const auto& [t0, T0] = trajectory_[trajectory_.size() - 2];
      const double f = t1 > t0 ? static_cast<double>(scan.stamp_ns - t1) / static_cast<double>(t1 - t0) : 0.0;
      prior = T1 * interpolate(geometry::Pose2(), T0.inverse() * T1, std::min(f, 3.0));
    }
    if (!prior) prior = T1;
  } else if (initial_) {
    prior = initial_;
  }
  geometry::Pose2 pose = prior.value_or(geometry::Pose2());
  double q = prior ? quality(pts, pose) : 0.0;
  bool good = false;
  if (prior && pts.size() >= 20) {
    mrpt_module::PointMap cur;
    cur.assign(toFloats(pts));
    const mrpt_module::IcpResult e = impl_->icp->align(impl_->map_points, cur, prior->x, prior->y, prior->yaw, false);
    const geometry::Pose2 est(e.x, e.y, e.phi);
    const geometry::Pose2 corr = prior->inverse() * est;
    const double qe = quality(pts, est);
    const bool plausible = !found_ || (std::hypot(corr.x, corr.y) <= options_.max_correction_m &&
                                       std::abs(corr.yaw) <= geometry::degToRad(options_.max_correction_deg));
    if (plausible && qe >= options_.min_quality) {
      pose = est;
      q = qe;
      good = true;
    }
  }
  // Not found yet, or lost: a global search now and then.
  const bool searching = !found_ || lost_;
  if (!good && searching && pts.size() >= 20 &&
      (last_search_ns_ == INT64_MIN || scan.stamp_ns - last_search_ns_ >= secondsToNs(options_.relocalize_period_s))) {
    last_search_ns_ = scan.stamp_ns;
    ++global_searches_;
    const auto [g, gq] = globalSearch(pts);
    if (gq >= options_.global_min_quality) {
      pose = g;
      q = gq;
      good = true;
      trajectory_.clear();  // the motion before the jump says nothing about the motion after it
    }
  }
  if (good) {
    found_ = true;
    if (lost_) skips_.skip("localization recovered", std::to_string(scan.stamp_ns) + " ns");
    lost_ = false;
    last_good_ns_ = scan.stamp_ns;
  } else if (found_ && !lost_ && trajectory_.empty()) {
    last_good_ns_ = scan.stamp_ns;  // the start pose counts as the last good one
  } else if (found_ && !lost_ && scan.stamp_ns - last_good_ns_ > secondsToNs(options_.lost_after_s)) {
    lost_ = true;
    ++lost_events_;
    skips_.skip("localization lost", "quality " + std::to_string(q) + " at " + std::to_string(scan.stamp_ns) + " ns");
  }
  last_quality_ = q;
  if (found_) {
    trajectory_.emplace_back(scan.stamp_ns, pose);
    if (trajectory_.size() > 64) trajectory_.erase(trajectory_.begin(), trajectory_.begin() + 32);
  }
  addQualitySecond(seconds_, scan.stamp_ns, q, lost_ || !found_);
  cpu_ms_.push_back(threadCpuMs() - cpu0);
}

PlatformPose MapLocalizationProvider::poseAt(int64_t t) {
  PlatformPose out;
  out.stamp_ns = t;
  out.quality = last_quality_;
  if (!poseOnTrajectory(trajectory_, t, out)) return out;
  if (lost_) out.status = PoseStatus::kLost;
  return out;
}

}  // namespace laflector::platform
