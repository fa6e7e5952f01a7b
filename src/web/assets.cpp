#include "web/assets.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "common/data_path.h"
#include "common/error.h"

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
  // The shipped page (common/data_path.h): the source tree's web/ from the
  // build tree, PREFIX/share/laflector/web installed, never the source tree then.
  return check(dataPath("web"), describeDataRoot());
}

}  // namespace laflector::web
