#pragma once
/// @file The apps' side of mrpt_module/api.h: loads liblaflector_mrpt.so on
/// first use and wraps its table. Where the module is (one rule, as
/// common/data_path.h for the data):
///  1. LAFLECTOR_MRPT_MODULE, when set: the module file itself.
///  2. An executable in the build tree: <build>/lib/liblaflector_mrpt.so.
///  3. Installed: <its folder>/../<libdir>/laflector/liblaflector_mrpt.so.
/// A module that cannot be loaded is an Error naming the file and dlerror().

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mrpt_module/api.h"

namespace laflector::mrpt_module {

/// The module's table (loaded once, thread-safe); throws Error.
const Api& api();
/// The file api() loads (or loaded).
std::string modulePath();
/// True once api() has loaded the module (for tests of the start-up cost).
bool loaded();

/// cv::imwrite / cv::imread through the module.
bool writeImage(const std::string& path, const cv::Mat& image);
cv::Mat readImage(const std::string& path, int flags);

/// A CSimplePointsMap (2D points, z = 0).
class PointMap {
 public:
  PointMap();
  ~PointMap();
  PointMap(PointMap&& o) noexcept;
  PointMap& operator=(PointMap&& o) noexcept;
  PointMap(const PointMap&) = delete;
  PointMap& operator=(const PointMap&) = delete;
  /// Replaces the points (as floats, as insertPointFast takes them).
  void assign(const std::vector<float>& xy);
  void swap(PointMap& o) noexcept { std::swap(handle_, o.handle_); }
  const void* handle() const { return handle_; }

 private:
  void* handle_ = nullptr;
};

/// A CICP with its options.
class Icp {
 public:
  explicit Icp(const IcpOptions& options);
  ~Icp();
  Icp(Icp&& o) noexcept;
  Icp& operator=(Icp&& o) noexcept;
  Icp(const Icp&) = delete;
  Icp& operator=(const Icp&) = delete;
  /// Aligns `current` to `reference` from (x, y, phi); goodness and
  /// iterations are filled only when with_info.
  IcpResult align(const PointMap& reference, const PointMap& current, double x, double y, double phi,
                  bool with_info = true) const;

 private:
  void* handle_ = nullptr;
};

}  // namespace laflector::mrpt_module
