#include "web/assets.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "common/error.h"

#ifndef LAFLECTOR_WEB_SOURCE_DIR
#define LAFLECTOR_WEB_SOURCE_DIR ""
#endif

namespace laflector::web {

std::string webAssetDir(const std::string& explicit_dir) {
  namespace fs = std::filesystem;
  const auto check = [](const fs::path& dir, const std::string& from) {
    std::error_code ec;
    if (!fs::is_regular_file(dir / "index.html", ec))
      throw ConfigError("web assets (" + from + "): no index.html in '" + dir.string() + "'");
    return dir.string();
  };
  if (!explicit_dir.empty()) return check(explicit_dir, "--assets");
  if (const char* env = std::getenv("LAFLECTOR_WEB_DIR"); env && *env) return check(env, "LAFLECTOR_WEB_DIR");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "laflector" / "web";
    if (fs::is_regular_file(installed / "index.html", ec)) return installed.string();
  }
  return check(LAFLECTOR_WEB_SOURCE_DIR, "source tree");
}

}  // namespace laflector::web
