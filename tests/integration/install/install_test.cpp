// cmake --install into a temporary prefix, then the installed apps run from
// another directory: the tracker and the report on a real recording give
// exactly what the build tree's apps give, they read the shipped data under
// PREFIX/share/laflector (a model removed there is an error naming that
// path, never a silent fall-back to the source tree), and the systemd units
// point at PREFIX/bin and pass systemd-analyze verify. The .deb holds the same
// and declares the libraries it needs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "testing/process.h"

#include "testing/test_util.h"

namespace laflector {
namespace {

namespace fs = std::filesystem;

const char* kSite = "name: counting\nsensors:\n  - name: lidar\n    topic: /scan\n    pose: {x: 0, y: 0, yaw_deg: 90}\n"
                    "zones:\n  - name: front\n    polygon: [[-3, 0], [3, 0], [3, 4], [-3, 4]]\n";

std::string buildDir() { return fs::path(testing::binDir()).parent_path().string(); }

/// Writes the counting site and a trees detector file into `work`, then runs
/// `bin`/laflector-tracker from `work` (neither the prefix nor the source
/// tree) on `bag` into `work`/`csv`.
testing::CommandResult trackFrom(const std::string& bin, const std::string& work, const std::string& bag,
                                 const std::string& csv) {
  std::ofstream(work + "/site.yaml") << kSite;
  std::ofstream(work + "/trees.yaml") << "detector: trees\n";  // reads the shipped model
  return testing::runCommand("cd " + work + " && " + bin + "/laflector-tracker --site site.yaml --input " + bag +
                                 " --detector-options trees.yaml --tracks-csv " + csv + " --quiet 2>&1",
                             300);
}

// One prefix per test process: installing takes a few seconds.
const std::string& prefix() {
  static const std::string p = [] {
    const std::string dir = testing::makeTempDir("install_prefix");
    const auto r = testing::runCommand("cmake --install " + buildDir() + " --prefix " + dir + " 2>&1", 300);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir;
  }();
  return p;
}

TEST(InstallTest, EveryAppAndTheShippedDataLandUnderThePrefix) {
  const std::string p = prefix();
  int apps = 0;
  for (const auto& e : fs::directory_iterator(testing::binDir())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("laflector-", 0) != 0) continue;
    ++apps;
    EXPECT_TRUE(fs::exists(p + "/bin/" + name)) << name << " is not installed";
  }
  EXPECT_GE(apps, 14);
  for (const char* f : {"drivers/sim.ini", "drivers/rplidar.ini", "models/trees_legs.yml.gz", "models/petra_cnn.onnx",
                        "tracker_default.yaml", "bump_default.yaml", "sim_lab/world.yaml", "systemd/laflector.env",
                        "scripts/train_cnn.py"})
    EXPECT_TRUE(fs::exists(p + "/share/laflector/" + f)) << f;
  if (fs::exists(buildDir() + "/share/laflector_lcm_types.jar")) {
    EXPECT_TRUE(fs::exists(p + "/share/laflector/laflector_lcm_types.jar"));
  }
  if (fs::exists(testing::sourceDir() + "/web")) {
    EXPECT_TRUE(fs::exists(p + "/share/laflector/web"));
  }
}

TEST(InstallTest, SystemdUnitsRunThePrefixAppsAndVerify) {
  const std::string p = prefix();
  const std::string units = p + "/lib/systemd/system";
  for (const char* u : {"laflector-node@.service", "laflector-tracker.service", "laflector-report.service",
                        "laflector-web.service", "laflector.target"}) {
    const std::string text = testing::readFile(units + "/" + u);
    ASSERT_FALSE(text.empty()) << u;
    EXPECT_EQ(text.find("@LAFLECTOR_BIN@"), std::string::npos) << u;
    if (std::string(u).find(".service") != std::string::npos) {
      EXPECT_NE(text.find("ExecStart=" + p + "/bin/laflector-"), std::string::npos) << text;
      EXPECT_NE(text.find("Restart=on-failure"), std::string::npos) << u;
      EXPECT_NE(text.find("EnvironmentFile=-/etc/laflector/laflector.env"), std::string::npos) << u;
    }
  }
  if (testing::runCommand("command -v systemd-analyze").exit_code != 0) GTEST_SKIP() << "no systemd-analyze";
  // laflector-web.service needs laflector-web, which may not be built.
  std::string list = units + "/laflector-node@lidar0.service " + units + "/laflector-tracker.service " + units +
                     "/laflector-report.service";
  if (fs::exists(p + "/bin/laflector-web")) list += " " + units + "/laflector-web.service";
  fs::copy_file(units + "/laflector-node@.service", units + "/laflector-node@lidar0.service",
                fs::copy_options::overwrite_existing);
  const auto r = testing::runCommand("SYSTEMD_LOG_LEVEL=warning systemd-analyze verify " + list + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // Anything it says about our units (other units on the machine are not ours to judge).
  std::regex ours("laflector[^\\n]*");
  for (std::sregex_iterator it(r.output.begin(), r.output.end(), ours), end; it != end; ++it)
    ADD_FAILURE() << it->str();
  fs::remove(units + "/laflector-node@lidar0.service");
}

TEST(InstallTest, InstalledTrackerAndReportRunFromAnotherDirectoryOnARecording) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros2/counting_example2");
  const std::string p = prefix();
  const std::string work = testing::makeTempDir("install_run");  // cwd: neither the prefix nor the source tree
  auto tracker = [&](const std::string& bin, const std::string& out) { return trackFrom(bin, work, bag, out); };
  const auto built = tracker(testing::binDir(), "built.csv");
  ASSERT_EQ(built.exit_code, 0) << built.output;
  const auto installed = tracker(p + "/bin", "installed.csv");
  ASSERT_EQ(installed.exit_code, 0) << installed.output;
  const std::string csv = testing::readFile(work + "/installed.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100);
  EXPECT_EQ(csv, testing::readFile(work + "/built.csv"));
  // The report of those tracks, installed and built alike.
  auto report = [&](const std::string& bin, const std::string& out) {
    return testing::runCommand("cd " + work + " && " + bin + "/laflector-report --site site.yaml --tracks installed.csv --out " +
                                   out + " 2>&1",
                               120);
  };
  const auto rb = report(testing::binDir(), "report_built");
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  const auto ri = report(p + "/bin", "report_installed");
  ASSERT_EQ(ri.exit_code, 0) << ri.output;
  EXPECT_NE(ri.output.find("unique visitors"), std::string::npos) << ri.output;
  const std::string summary = testing::readFile(work + "/report_installed/summary.json");
  EXPECT_FALSE(summary.empty());
  EXPECT_EQ(summary, testing::readFile(work + "/report_built/summary.json"));
  // The installed tracker reads its model from the prefix only.
  const std::string model = p + "/share/laflector/models/trees_legs.yml.gz";
  fs::rename(model, model + ".away");
  const auto missing = tracker(p + "/bin", "missing.csv");
  fs::rename(model + ".away", model);
  EXPECT_NE(missing.exit_code, 0) << missing.output;
  EXPECT_NE(missing.output.find(model), std::string::npos) << missing.output;
}

TEST(InstallTest, InstalledWebServerServesTheShippedPageFromAnotherDirectory) {
  const std::string p = prefix();
  if (!fs::exists(p + "/bin/laflector-web")) GTEST_SKIP() << "laflector-web is not built";
  const std::string work = testing::makeTempDir("install_web");
  std::ofstream(work + "/site.yaml") << kSite;
  const std::string url = "udpm://239.255.76.67:" + std::to_string(7000 + (getpid() + 1301) % 2000) + "?ttl=0";
  auto serve = [&](const std::string& log) {
    return std::make_unique<testing::BackgroundProcess>("cd " + work + " && exec " + p +
                                                            "/bin/laflector-web --site site.yaml --listen 127.0.0.1:0 "
                                                            "--duration 20 --lcm-url '" + url + "'",
                                                        work + "/" + log);
  };
  auto web = serve("web.log");
  std::smatch m;
  std::string out;
  for (int i = 0; i < 500; ++i) {
    out = web->output();
    if (std::regex_search(out, m, std::regex("serving http://127\\.0\\.0\\.1:([0-9]+)/"))) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(m.size(), 2u) << out;
  const std::string base = "http://127.0.0.1:" + m[1].str();
  const auto page = testing::runCommand("curl -sf " + base + "/");
  ASSERT_EQ(page.exit_code, 0) << page.output;
  EXPECT_EQ(page.output, testing::readFile(p + "/share/laflector/web/index.html"));
  const auto state = testing::runCommand("curl -sf " + base + "/api/state");
  ASSERT_EQ(state.exit_code, 0) << state.output;
  EXPECT_NE(state.output.find("\"people\":0"), std::string::npos) << state.output;
  web->stop(SIGTERM);
  // With the prefix's page gone it says where it looked (the prefix), never serving the source tree's.
  fs::rename(p + "/share/laflector/web", p + "/share/laflector/web.away");
  auto missing = serve("missing.log");
  const int rc = missing->wait(20.0);
  fs::rename(p + "/share/laflector/web.away", p + "/share/laflector/web");
  EXPECT_NE(rc, 0) << missing->output();
  EXPECT_NE(missing->output().find(p + "/share/laflector/web"), std::string::npos) << missing->output();
}

// The .deb that `cpack -G DEB` makes: it declares the libraries the apps link
// (dpkg-shlibdeps), holds every built app under /usr/bin with its data under
// /usr/share/laflector, carries the maintainer scripts, and its unpacked
// tracker gives the build tree's tracks on a recording.
TEST(InstallTest, DebianPackageDeclaresItsLibrariesAndItsUnpackedTrackerMatchesTheBuild) {
  if (testing::runCommand("command -v dpkg-deb && command -v dpkg-shlibdeps && command -v cpack").exit_code != 0)
    GTEST_SKIP() << "no dpkg-deb, dpkg-shlibdeps or cpack";
  const std::string out = testing::makeTempDir("install_deb");
  const auto made =
      testing::runCommand("cpack --config " + buildDir() + "/CPackConfig.cmake -G DEB -B " + out + " 2>&1", 600);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  std::string deb;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".deb") deb = e.path().string();
  ASSERT_FALSE(deb.empty()) << made.output;

  const auto depends = testing::runCommand("dpkg-deb -f " + deb + " Depends");
  ASSERT_EQ(depends.exit_code, 0) << depends.output;
  for (const char* lib : {"fonts-dejavu-core", "liblcm1", "libmrpt-maps2.5", "libmrpt-hwdrivers2.5", "libopencv-core406",
                          "libyaml-cpp0.7", "libmosquitto1", "libcurl4"})
    EXPECT_NE(depends.output.find(lib), std::string::npos) << lib << " not in Depends: " << depends.output;
  const auto info = testing::runCommand("dpkg-deb -I " + deb);
  EXPECT_NE(info.output.find("postinst"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("postrm"), std::string::npos) << info.output;

  const auto contents = testing::runCommand("dpkg-deb -c " + deb);
  ASSERT_EQ(contents.exit_code, 0) << contents.output;
  int apps = 0;
  for (const auto& e : fs::directory_iterator(testing::binDir())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("laflector-", 0) != 0) continue;
    ++apps;
    EXPECT_NE(contents.output.find("./usr/bin/" + name + "\n"), std::string::npos) << name << " is not in the package";
  }
  EXPECT_GE(apps, 14);
  for (const char* f : {"models/trees_legs.yml.gz", "drivers/sim.ini", "tracker_default.yaml", "sim_lab/world.yaml"})
    EXPECT_NE(contents.output.find("./usr/share/laflector/" + std::string(f)), std::string::npos) << f;
  EXPECT_NE(contents.output.find("laflector-tracker.service"), std::string::npos);
  EXPECT_EQ(contents.output.find(testing::sourceDir()), std::string::npos) << "a build path in the package";

  // Unpacked anywhere, its tracker reads its own share/laflector and tracks as the build does.
  LAFLECTOR_REQUIRE_DATA(bag, "ros2/counting_example2");
  const std::string root = out + "/root";
  ASSERT_EQ(testing::runCommand("dpkg-deb -x " + deb + " " + root).exit_code, 0);
  const auto built = trackFrom(testing::binDir(), out, bag, "built.csv");
  ASSERT_EQ(built.exit_code, 0) << built.output;
  const auto unpacked = trackFrom(root + "/usr/bin", out, bag, "unpacked.csv");
  ASSERT_EQ(unpacked.exit_code, 0) << unpacked.output;
  const std::string csv = testing::readFile(out + "/unpacked.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100);
  EXPECT_EQ(csv, testing::readFile(out + "/built.csv"));
}

}  // namespace
}  // namespace laflector
