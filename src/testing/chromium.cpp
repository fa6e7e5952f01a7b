#include "testing/chromium.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace laflector::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

std::string findChromium() {
  if (const char* env = std::getenv("LAFLECTOR_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::filesystem::path p = std::filesystem::path(dir) / name;
      if (access(p.c_str(), X_OK) == 0) return p.string();
    }
  }
  return {};
}

HeadlessChromium::HeadlessChromium(const std::string& url, const std::string& profile_dir, int width, int height,
                                   double timeout_s) {
  const std::string exe = findChromium();
  if (exe.empty()) throw std::runtime_error("chromium not found (apt-get install chromium)");
  std::filesystem::create_directories(profile_dir);
  log_path_ = profile_dir + "/chromium.log";
  int to_child[2], from_child[2];
  if (pipe(to_child) != 0 || pipe(from_child) != 0) throw std::runtime_error("pipe() failed");
  const std::vector<std::string> args = {
      exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
      "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--disable-default-apps", "--mute-audio",
      "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
      "--disable-backgrounding-occluded-windows", "--hide-scrollbars", "--force-device-scale-factor=1",
      "--user-data-dir=" + profile_dir, "--remote-debugging-pipe",
      "--window-size=" + std::to_string(width) + "," + std::to_string(height), url};
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork() failed");
  if (pid_ == 0) {
    setpgid(0, 0);
    const int log = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      dup2(log, 1);
      dup2(log, 2);
    }
    // fds 3 and 4 are the protocol; make sure the pipe ends do not collide.
    const int in = fcntl(to_child[0], F_DUPFD, 10), out = fcntl(from_child[1], F_DUPFD, 10);
    dup2(in, 3);
    dup2(out, 4);
    for (int fd = 5; fd < 1024; ++fd) close(fd);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid_, pid_);
  close(to_child[0]);
  close(from_child[1]);
  to_fd_ = to_child[1];
  from_fd_ = from_child[0];
  signal(SIGPIPE, SIG_IGN);  // a dead browser is an error answer, not the end of the test

  const auto t0 = Clock::now();
  std::string target;
  while (target.empty()) {
    if (secondsSince(t0) > timeout_s) throw std::runtime_error("chromium: no page target (see " + log_path_ + ")");
    const json r = call("Target.getTargets", json::object(), timeout_s, true);
    for (const auto& t : r.at("targetInfos"))
      if (t.value("type", "") == "page") target = t.value("targetId", "");
    if (target.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  session_ = call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}}, timeout_s, true).at("sessionId");
  call("Runtime.enable", json::object(), timeout_s);
}

HeadlessChromium::~HeadlessChromium() {
  if (pid_ > 0) {
    try {
      call("Browser.close", json::object(), 3.0, true);
    } catch (...) {
    }
    int status = 0;
    const auto t0 = Clock::now();
    while (waitpid(pid_, &status, WNOHANG) == 0 && secondsSince(t0) < 3.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(-pid_, SIGKILL);  // whatever is left of its group (renderers, zygote)
    waitpid(pid_, &status, WNOHANG);
  }
  if (to_fd_ >= 0) close(to_fd_);
  if (from_fd_ >= 0) close(from_fd_);
}

json HeadlessChromium::call(const std::string& method, const json& params, double timeout_s, bool browser) {
  const int id = next_id_++;
  json msg = {{"id", id}, {"method", method}, {"params", params}};
  if (!browser) msg["sessionId"] = session_;
  std::string text = msg.dump();
  text.push_back('\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(to_fd_, text.data() + done, text.size() - done);
    if (n <= 0) throw std::runtime_error("chromium: cannot send " + method + " (see " + log_path_ + ")");
    done += static_cast<std::size_t>(n);
  }
  const json answer = receive(id, timeout_s);
  if (answer.contains("error")) throw std::runtime_error("chromium: " + method + ": " + answer["error"].dump());
  return answer.value("result", json::object());
}

json HeadlessChromium::receive(int id, double timeout_s) {
  const auto t0 = Clock::now();
  for (;;) {
    std::size_t nul;
    while ((nul = buffer_.find('\0')) != std::string::npos) {
      const std::string one = buffer_.substr(0, nul);
      buffer_.erase(0, nul + 1);
      json m = json::parse(one, nullptr, false);
      if (!m.is_discarded() && m.contains("id") && m["id"] == id) return m;  // events and others: ignored
    }
    const double left = timeout_s - secondsSince(t0);
    if (left <= 0) throw std::runtime_error("chromium: no answer within " + std::to_string(timeout_s) + " s");
    pollfd p{from_fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
    char buf[65536];
    const ssize_t n = read(from_fd_, buf, sizeof buf);
    if (n <= 0) throw std::runtime_error("chromium: the browser closed the pipe (see " + log_path_ + ")");
    buffer_.append(buf, static_cast<std::size_t>(n));
  }
}

json HeadlessChromium::evaluate(const std::string& expression, double timeout_s) {
  const json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, timeout_s);
  if (r.contains("exceptionDetails"))
    throw std::runtime_error("chromium: JavaScript error in '" + expression + "': " + r["exceptionDetails"].dump());
  return r.at("result").value("value", json());
}

bool HeadlessChromium::waitFor(const std::string& expression, double timeout_s) {
  const auto t0 = Clock::now();
  while (secondsSince(t0) < timeout_s) {
    const json v = evaluate("!!(" + expression + ")");
    if (v.is_boolean() && v.get<bool>()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::string HeadlessChromium::screenshotPng() {
  const json r = call("Page.captureScreenshot", {{"format", "png"}}, 20.0);
  return decodeBase64(r.at("data").get<std::string>());
}

double HeadlessChromium::cpuSeconds() const {
  // utime + stime of the browser and every process descending from it (its
  // zygote and renderers start sessions of their own, so not its group).
  struct Proc {
    long ppid = 0;
    double cpu_s = 0;
  };
  std::map<long, Proc> procs;
  const long tick = sysconf(_SC_CLK_TCK);
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "stat");
    std::string line;
    if (!std::getline(f, line)) continue;
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string state, skip;
    Proc p;
    rest >> state >> p.ppid;
    for (int i = 0; i < 9; ++i) rest >> skip;  // pgrp .. cmajflt (fields 5-13)
    double ut = 0, st = 0;
    rest >> ut >> st;
    p.cpu_s = (ut + st) / static_cast<double>(tick);
    procs[std::stol(name)] = p;
  }
  if (!procs.count(pid_)) return -1.0;
  double total = 0;
  for (const auto& [pid, p] : procs) {
    long a = pid;
    for (int depth = 0; depth < 16 && a > 1; ++depth) {
      if (a == pid_) {
        total += p.cpu_s;
        break;
      }
      const auto it = procs.find(a);
      if (it == procs.end()) break;
      a = it->second.ppid;
    }
  }
  return total;
}

std::string decodeBase64(const std::string& text) {
  std::string out;
  int val = 0, bits = -8;
  for (const unsigned char c : text) {
    int d;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    else if (c >= '0' && c <= '9') d = c - '0' + 52;
    else if (c == '+') d = 62;
    else if (c == '/') d = 63;
    else continue;  // padding, whitespace
    val = ((val << 6) | d) & 0xFFFFFF;
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((val >> bits) & 0xFF));
      bits -= 8;
    }
  }
  return out;
}

}  // namespace laflector::testing
