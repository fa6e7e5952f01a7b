#pragma once
/// @file Helpers shared by tests: where the real recordings and the built
/// apps are, temporary folders, and running an app as a user would.

#include <string>

namespace laflector::testing {

/// Folder of the real recordings (../shared/data), from LAFLECTOR_DATA_DIR.
std::string dataDir();
/// dataDir() + "/" + relative; empty string when that file is absent.
std::string dataFile(const std::string& relative);
/// Project source root.
std::string sourceDir();
/// build/bin, where every app lands.
std::string binDir();
/// A fresh, empty temporary folder, removed with everything in it when the test
/// process ends (set LAFLECTOR_KEEP_TEST_DIRS=1 to keep it).
std::string makeTempDir(const std::string& prefix = "laflector_test");

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};
/// Runs a shell command, capturing its output; `timeout_s` kills it when exceeded.
CommandResult runCommand(const std::string& command, int timeout_s = 120);
/// Reads a whole file into a string ("" when missing).
std::string readFile(const std::string& path);

}  // namespace laflector::testing

/// Skips the current test when a real recording is not present.
#define LAFLECTOR_REQUIRE_DATA(path_var, relative)                                   \
  const std::string path_var = ::laflector::testing::dataFile(relative);            \
  if (path_var.empty()) GTEST_SKIP() << "recording not found: " << (relative)
