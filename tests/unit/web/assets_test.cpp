// Where laflector-web finds its page: --assets, then $LAFLECTOR_WEB_DIR, then
// the install prefix, then the source tree; a folder without index.html is
// a clear error.
#include "web/assets.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "testing/test_util.h"

namespace laflector::web {
namespace {

TEST(WebAssetsTest, ExplicitThenEnvironmentThenSourceTree) {
  const std::string dir = testing::makeTempDir("web_assets_dir");
  std::ofstream(dir + "/index.html") << "<html></html>";
  const std::string empty = testing::makeTempDir("web_assets_empty");
  EXPECT_EQ(webAssetDir(dir), dir);
  try {
    webAssetDir(empty);
    FAIL() << "a folder without index.html was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(empty), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--assets"), std::string::npos) << e.what();
  }
  setenv("LAFLECTOR_WEB_DIR", dir.c_str(), 1);
  EXPECT_EQ(webAssetDir(), dir);
  setenv("LAFLECTOR_WEB_DIR", empty.c_str(), 1);
  EXPECT_THROW(webAssetDir(), ConfigError);
  unsetenv("LAFLECTOR_WEB_DIR");
  // A test binary is not an installed app: the source tree's page.
  const std::filesystem::path source = webAssetDir();
  EXPECT_EQ(source, std::filesystem::path(testing::sourceDir()) / "web");
  EXPECT_TRUE(std::filesystem::is_regular_file(source / "dashboard.js"));
}

}  // namespace
}  // namespace laflector::web
