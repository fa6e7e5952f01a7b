#pragma once
/// @file What the site's evidence grid says about a point (the tracker's
/// view of mapping::EvidenceGrid; the tracker pipeline adapts one to the
/// other, so tracking does not depend on mapping).

#include <Eigen/Core>

namespace laflector::tracking {

class StaticEvidence {
 public:
  virtual ~StaticEvidence() = default;
  /// p (site frame) is on a surface that is always there (static structure).
  virtual bool isStatic(const Eigen::Vector2d& p_site) const = 0;
  /// p's cell has been seen free (a beam passed through it), or has not been
  /// observed often enough to say it never was (no verdict: not evidence).
  virtual bool seenFree(const Eigen::Vector2d& p_site) const = 0;
};

}  // namespace laflector::tracking
