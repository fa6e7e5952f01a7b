#include "mrpt_module/client.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <utility>

#include <opencv2/core/mat.hpp>

#include "common/data_path.h"
#include "common/error.h"

// Set by src/mrpt_module/CMakeLists.txt for this file only.
#ifndef LAFLECTOR_MODULE_BUILD_PATH
#define LAFLECTOR_MODULE_BUILD_PATH "liblaflector_mrpt.so"
#endif
#ifndef LAFLECTOR_BIN_TO_MODULE
#define LAFLECTOR_BIN_TO_MODULE "../lib/laflector/liblaflector_mrpt.so"
#endif

namespace laflector::mrpt_module {

namespace {

std::string computePath() {
  if (const char* env = std::getenv("LAFLECTOR_MRPT_MODULE"); env && *env) return env;
  if (dataRoot().kind != DataRoot::Kind::kInstalled) return LAFLECTOR_MODULE_BUILD_PATH;
  const std::string exe = executablePath();
  return (std::filesystem::path(exe).parent_path() / LAFLECTOR_BIN_TO_MODULE).lexically_normal().string();
}

std::once_flag g_once;
const Api* g_api = nullptr;
std::string g_error;

void load() {
  const std::string path = modulePath();
  // RTLD_LOCAL: MRPT's and OpenCV's symbols stay out of the app's scope.
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = dlerror();
    g_error = "cannot load the MRPT module " + path + " (rawlogs, scan matching, maps and pictures need it): " +
              (e ? e : "unknown error");
    return;
  }
  using Entry = const Api* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(h, "laflector_mrpt_module_api"));
  const Api* a = entry ? entry() : nullptr;
  if (!a || a->abi != kAbiVersion) {
    g_error = path + ": not this build's MRPT module (no laflector_mrpt_module_api of ABI " +
              std::to_string(kAbiVersion) + ")";
    return;
  }
  g_api = a;  // never unloaded: its code runs until exit
}

}  // namespace

std::string modulePath() {
  static const std::string path = computePath();
  return path;
}

const Api& api() {
  std::call_once(g_once, load);
  if (!g_api) throw Error(g_error);
  return *g_api;
}

bool loaded() { return g_api != nullptr; }

bool writeImage(const std::string& path, const cv::Mat& image) { return api().image_write(path, image); }

cv::Mat readImage(const std::string& path, int flags) {
  cv::Mat out;
  api().image_read(path, flags, out);
  return out;
}

PointMap::PointMap() : handle_(api().points_new()) {}
PointMap::~PointMap() {
  if (handle_) api().points_free(handle_);
}
PointMap::PointMap(PointMap&& o) noexcept : handle_(std::exchange(o.handle_, nullptr)) {}
PointMap& PointMap::operator=(PointMap&& o) noexcept {
  std::swap(handle_, o.handle_);
  return *this;
}
void PointMap::assign(const std::vector<float>& xy) { api().points_assign(handle_, xy.data(), xy.size() / 2); }

Icp::Icp(const IcpOptions& options) : handle_(api().icp_new(options)) {}
Icp::~Icp() {
  if (handle_) api().icp_free(handle_);
}
Icp::Icp(Icp&& o) noexcept : handle_(std::exchange(o.handle_, nullptr)) {}
Icp& Icp::operator=(Icp&& o) noexcept {
  std::swap(handle_, o.handle_);
  return *this;
}
IcpResult Icp::align(const PointMap& reference, const PointMap& current, double x, double y, double phi,
                     bool with_info) const {
  return api().icp_align(handle_, reference.handle(), current.handle(), x, y, phi, with_info);
}

}  // namespace laflector::mrpt_module
