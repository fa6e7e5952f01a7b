#include "platform/pose_eval.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/csv.h"
#include "common/error.h"
#include "platform/pose_provider.h"

namespace laflector::platform {

std::vector<StampedPose> readPosesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the poses CSV");
  std::string line;
  if (!std::getline(in, line) || csv::trimField(line) != "t,x,y,yaw_rad")
    throw InputError(path + ": expected the header 't,x,y,yaw_rad'");
  std::vector<StampedPose> out;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (csv::isBlankOrComment(line)) continue;
    const auto f = csv::splitLine(line);
    std::optional<double> v[4];
    if (f.size() == 4)
      for (int i = 0; i < 4; ++i) v[i] = csv::parseNumber(f[static_cast<std::size_t>(i)]);
    if (f.size() != 4 || !v[0] || !v[1] || !v[2] || !v[3] || !std::isfinite(*v[0]) || !std::isfinite(*v[1]) ||
        !std::isfinite(*v[2]) || !std::isfinite(*v[3]))
      throw InputError(path + ":" + std::to_string(n) + ": expected 4 finite numbers t,x,y,yaw_rad");
    out.push_back({*v[0], geometry::Pose2(*v[1], *v[2], *v[3])});
  }
  return out;
}

PoseErrors poseErrors(const std::vector<StampedPose>& est, const std::vector<StampedPose>& truth) {
  std::vector<double> e, a;
  for (const auto& p : est) {
    const auto it = std::lower_bound(truth.begin(), truth.end(), p.t,
                                     [](const StampedPose& s, double t) { return s.t < t; });
    if (it == truth.end() || (it == truth.begin() && it->t > p.t)) continue;
    geometry::Pose2 g = it->pose;
    if (it->t > p.t) {
      const auto& lo = *(it - 1);
      g = interpolate(lo.pose, it->pose, (p.t - lo.t) / (it->t - lo.t));
    }
    e.push_back(std::hypot(p.pose.x - g.x, p.pose.y - g.y));
    a.push_back(geometry::radToDeg(std::abs(geometry::wrapAngle(p.pose.yaw - g.yaw))));
  }
  PoseErrors r;
  r.compared = static_cast<int>(e.size());
  if (e.empty()) return r;
  auto q = [](std::vector<double> v, double f) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))];
  };
  r.median_m = q(e, 0.5);
  r.p95_m = q(e, 0.95);
  r.max_m = *std::max_element(e.begin(), e.end());
  r.median_deg = q(a, 0.5);
  r.p95_deg = q(a, 0.95);
  r.max_deg = *std::max_element(a.begin(), a.end());
  return r;
}

}  // namespace laflector::platform
