#include "common/data_path.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "common/error.h"

// Set by src/common/CMakeLists.txt for this file only.
#ifndef LAFLECTOR_SOURCE_DIR
#define LAFLECTOR_SOURCE_DIR "."
#endif
#ifndef LAFLECTOR_BUILD_DIR
#define LAFLECTOR_BUILD_DIR "."
#endif
#ifndef LAFLECTOR_BIN_TO_DATA
#define LAFLECTOR_BIN_TO_DATA "../share/laflector"
#endif

namespace laflector {
namespace fs = std::filesystem;

namespace {

/// True when `path` is `dir` or inside it (both made absolute and normal).
bool isInside(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  const fs::path d = fs::weakly_canonical(dir, ec);
  if (ec || d.empty()) return false;
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

DataRoot computeDataRoot() {
  DataRoot r;
  if (const char* env = std::getenv("LAFLECTOR_SHARE_DIR"); env && *env) {
    r.kind = DataRoot::Kind::kEnvironment;
    r.dir = env;
    return r;
  }
  const std::string exe = executablePath();
  if (exe.empty() || isInside(exe, LAFLECTOR_BUILD_DIR)) {
    r.kind = DataRoot::Kind::kBuildTree;
    r.dir = std::string(LAFLECTOR_SOURCE_DIR) + "/maps";
    return r;
  }
  r.kind = DataRoot::Kind::kInstalled;
  r.dir = (fs::path(exe).parent_path() / LAFLECTOR_BIN_TO_DATA).lexically_normal().string();
  if (r.dir.size() > 1 && r.dir.back() == '/') r.dir.pop_back();
  return r;
}

}  // namespace

std::string executablePath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

const DataRoot& dataRoot() {
  static const DataRoot root = computeDataRoot();
  return root;
}

std::string dataPath(const std::string& relative) {
  const DataRoot& r = dataRoot();
  if (r.kind != DataRoot::Kind::kBuildTree) return r.dir + "/" + relative;
  // The source tree keeps a few kinds of shipped files outside maps/.
  const std::string top = relative.substr(0, relative.find('/'));
  if (top == "web" || top == "scripts") return std::string(LAFLECTOR_SOURCE_DIR) + "/" + relative;
  if (relative == "laflector_lcm_types.jar") return std::string(LAFLECTOR_BUILD_DIR) + "/share/" + relative;
  return r.dir + "/" + relative;
}

std::string sourceTreePath(const std::string& relative) {
  if (dataRoot().kind != DataRoot::Kind::kBuildTree) return "";
  return std::string(LAFLECTOR_SOURCE_DIR) + "/" + relative;
}

void requireBuildTree(const std::string& what) {
  if (dataRoot().kind != DataRoot::Kind::kBuildTree)
    throw ConfigError(what + " needs the build tree; this app uses the " + describeDataRoot() + " data");
}

std::string describeDataRoot() {
  const DataRoot& r = dataRoot();
  switch (r.kind) {
    case DataRoot::Kind::kEnvironment: return "LAFLECTOR_SHARE_DIR (" + r.dir + ")";
    case DataRoot::Kind::kBuildTree: return "build tree (" + r.dir + ")";
    case DataRoot::Kind::kInstalled: break;
  }
  return "installed (" + r.dir + ")";
}

}  // namespace laflector
