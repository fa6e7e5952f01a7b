#pragma once
/// @file Helpers the odometry readers share (internal to src/sensors).

#include <algorithm>
#include <string>
#include <vector>

#include "sensors/odometry.h"

namespace laflector::sensors::detail {

inline std::string stripSlashOdo(std::string s) {
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  return s;
}

inline bool isTfType(const std::string& type) {
  return type == kRos1TfType || type == kRos1OldTfType || type == kRos2TfType;
}

/// Keeps the newest transform of each (parent, child) pair.
inline void keepStatic(std::vector<FrameTransform>& kept, const std::vector<FrameTransform>& tfs) {
  for (const auto& t : tfs) {
    auto it = std::find_if(kept.begin(), kept.end(),
                           [&](const FrameTransform& k) { return k.parent == t.parent && k.child == t.child; });
    if (it == kept.end()) kept.push_back(t);
    else *it = t;
  }
}

/// Samples of /tf: the odom_frame -> base_frame transforms (base_frame
/// empty: the first child of odom_frame).
class TfOdometry {
 public:
  TfOdometry(const OdometryReadOptions& o) : odom_(stripSlashOdo(o.odom_frame)), base_(stripSlashOdo(o.base_frame)) {}
  void add(const std::vector<FrameTransform>& tfs, int64_t record_ns, OdometryLog& log) {
    for (const auto& t : tfs) {
      if (t.parent != odom_) continue;
      if (base_.empty()) base_ = t.child;
      if (t.child != base_) continue;
      OdometrySample s;
      s.header_stamp_ns = t.stamp_ns;
      s.record_stamp_ns = record_ns;
      s.frame_id = t.parent;
      s.child_frame_id = t.child;
      s.T_odom_base = t.T_parent_child;
      log.samples.push_back(s);
    }
  }
  const std::string& odom() const { return odom_; }

 private:
  std::string odom_, base_;
};


}  // namespace laflector::sensors::detail
