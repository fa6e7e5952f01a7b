#include "testing/test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

namespace laflector::testing {
namespace fs = std::filesystem;

std::string dataDir() {
  const char* env = std::getenv("LAFLECTOR_DATA_DIR");
  if (env && *env) return env;
  return LAFLECTOR_DEFAULT_DATA_DIR;
}

std::string dataFile(const std::string& relative) {
  const std::string p = dataDir() + "/" + relative;
  return fs::exists(p) ? p : std::string();
}

std::string sourceDir() { return LAFLECTOR_SOURCE_DIR; }
std::string binDir() { return LAFLECTOR_BINARY_DIR "/bin"; }

namespace {
/// The folders makeTempDir() made, removed when the test process ends unless
/// LAFLECTOR_KEEP_TEST_DIRS is set (to look at a failing test's files).
class TempDirs {
 public:
  void add(const fs::path& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(p);
  }
  ~TempDirs() {
    const char* keep = std::getenv("LAFLECTOR_KEEP_TEST_DIRS");
    if (keep && *keep) return;
    std::error_code ec;
    for (const auto& d : dirs_) fs::remove_all(d, ec);
  }

 private:
  std::mutex mutex_;
  std::vector<fs::path> dirs_;
};
}  // namespace

std::string makeTempDir(const std::string& prefix) {
  static TempDirs made;
  static std::atomic<int> counter{0};
  const fs::path base = fs::temp_directory_path();
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path p = base / (prefix + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    if (fs::create_directory(p)) {
      made.add(p);
      return p.string();
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

CommandResult runCommand(const std::string& command, int timeout_s) {
  CommandResult r;
  const std::string full = "timeout -k 5 " + std::to_string(timeout_s) + " bash -c '" +
                           [&] {
                             std::string q;
                             for (char c : command) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
                             return q;
                           }() +
                           "' 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace laflector::testing
