#pragma once
/// @file Headless Chromium driven over the DevTools protocol on a pipe
/// (--remote-debugging-pipe: commands on fd 3, answers on fd 4, each a JSON
/// object ended by a NUL byte), for tests and benchmarks of the dashboard:
/// open a page, evaluate JavaScript in it, take a screenshot.

#include <sys/types.h>

#include <string>

#include <nlohmann/json.hpp>

namespace laflector::testing {

/// The chromium executable on PATH (or $LAFLECTOR_CHROMIUM), "" when none.
std::string findChromium();

class HeadlessChromium {
 public:
  /// Starts Chromium on `url` with a fresh profile in `profile_dir` (its log
  /// goes to profile_dir/chromium.log) and attaches to the page. Throws
  /// std::runtime_error when it cannot start or answer within `timeout_s`.
  HeadlessChromium(const std::string& url, const std::string& profile_dir, int width = 1280, int height = 800,
                   double timeout_s = 30.0);
  ~HeadlessChromium();
  HeadlessChromium(const HeadlessChromium&) = delete;
  HeadlessChromium& operator=(const HeadlessChromium&) = delete;

  /// One DevTools command on the page (or the browser when `browser`); its
  /// result, std::runtime_error on an error answer or a timeout.
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nlohmann::json::object(),
                      double timeout_s = 10.0, bool browser = false);
  /// The value of a JavaScript expression in the page (returnByValue).
  nlohmann::json evaluate(const std::string& expression, double timeout_s = 10.0);
  /// Polls `expression` every 50 ms until it is true; false after timeout_s.
  bool waitFor(const std::string& expression, double timeout_s);
  /// A PNG of the page as it is drawn now.
  std::string screenshotPng();
  pid_t pid() const { return pid_; }
  /// CPU time Chromium and every process it started used so far [s]; -1 if unknown.
  double cpuSeconds() const;

 private:
  nlohmann::json receive(int id, double timeout_s);
  pid_t pid_ = -1;
  int to_fd_ = -1, from_fd_ = -1;
  int next_id_ = 1;
  std::string session_;
  std::string buffer_;
  std::string log_path_;
};

/// Decodes standard base64 (padding optional, whitespace ignored).
std::string decodeBase64(const std::string& text);

}  // namespace laflector::testing
