#include "site_runner/supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace laflector::site_runner {

using Clock = std::chrono::steady_clock;

struct Supervisor::Child {
  ChildSpec spec;
  ChildStatus st;
  Clock::time_point started{}, next_start{};
  double backoff_s = 0;
};

namespace {

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string describeExit(int ws) {
  if (WIFEXITED(ws)) return "exit " + std::to_string(WEXITSTATUS(ws));
  if (WIFSIGNALED(ws)) return "signal " + std::to_string(WTERMSIG(ws)) + " (" + strsignal(WTERMSIG(ws)) + ")";
  return "status " + std::to_string(ws);
}

std::string fixed1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

}  // namespace

Supervisor::Supervisor(std::vector<ChildSpec> children, SupervisorOptions options, std::ostream& log)
    : options_(std::move(options)), log_(log) {
  for (auto& c : children) {
    Child ch;
    ch.st.name = c.name;
    ch.spec = std::move(c);
    ch.backoff_s = options_.restart_initial_s;
    children_.push_back(std::move(ch));
  }
  if (!options_.log_dir.empty()) std::filesystem::create_directories(options_.log_dir);
}

Supervisor::~Supervisor() { stopAll(); }

void Supervisor::start(Child& c) {
  std::vector<char*> argv;
  for (auto& a : c.spec.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = options_.log_dir.empty() ? "" : options_.log_dir + "/" + c.spec.name + ".log";
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw Error("laflector-site: fork failed for " + c.spec.name + ": " + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);                      // its own group: Ctrl-C reaches the supervisor, which stops it in order
    prctl(PR_SET_PDEATHSIG, SIGTERM);   // the supervisor killed: the child goes too
    if (getppid() != parent) _exit(1);  // ... even if that happened before prctl
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (!log_path.empty()) {
      const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
    }
    execv(argv[0], argv.data());
    std::fprintf(stderr, "laflector-site: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  c.st.pid = pid;
  c.st.state = ChildStatus::State::kRunning;
  c.started = Clock::now();
  log_ << "laflector-site: " << c.spec.name << (c.st.restarts > 0 ? " restarted" : " started") << " (pid " << pid
       << (c.st.restarts > 0 ? ", restart " + std::to_string(c.st.restarts) : std::string()) << "): "
       << shellLine(c.spec.argv) << std::endl;
}

void Supervisor::reap(Child& c, int ws) {
  const double up = secondsSince(c.started);
  c.st.pid = -1;
  c.st.last_exit = describeExit(ws);
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0 && !c.spec.restart_on_success) {
    c.st.state = ChildStatus::State::kDone;
    log_ << "laflector-site: " << c.spec.name << " ended (exit 0 after " << fixed1(up) << " s)" << std::endl;
    return;
  }
  if (up >= options_.stable_s) c.backoff_s = options_.restart_initial_s;  // it had been healthy
  c.st.state = ChildStatus::State::kWaiting;
  c.next_start = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.backoff_s));
  ++c.st.restarts;
  log_ << "laflector-site: " << c.spec.name << " died (" << c.st.last_exit << " after " << fixed1(up)
       << " s); restarting in " << fixed1(c.backoff_s) << " s (restart " << c.st.restarts << ")" << std::endl;
  c.backoff_s = std::min(options_.restart_max_s, c.backoff_s * 2);
}

int Supervisor::run(const std::atomic<bool>& stop, double duration_s) {
  const auto t0 = Clock::now();
  for (auto& c : children_) start(c);
  writeStatusFile();
  auto last_line = Clock::now(), last_file = Clock::now();
  while (!stop.load()) {
    if (duration_s > 0 && secondsSince(t0) >= duration_s) break;
    bool changed = false, any_left = false;
    for (auto& c : children_) {
      if (c.st.state == ChildStatus::State::kRunning) {
        int ws = 0;
        const pid_t r = waitpid(c.st.pid, &ws, WNOHANG);
        if (r == c.st.pid) {
          reap(c, ws);
          changed = true;
        }
      }
      if (c.st.state == ChildStatus::State::kWaiting && Clock::now() >= c.next_start && !stop.load()) {
        start(c);
        changed = true;
      }
      any_left = any_left || c.st.state != ChildStatus::State::kDone;
    }
    if (!any_left) {
      log_ << "laflector-site: every process ended" << std::endl;
      break;
    }
    if (changed || (options_.status_interval_s > 0 && secondsSince(last_line) >= options_.status_interval_s)) {
      log_ << "laflector-site: status: " << statusLine() << std::endl;
      last_line = Clock::now();
    }
    if (changed || secondsSince(last_file) >= 1.0) {
      writeStatusFile();
      last_file = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stopAll();
  writeStatusFile();
  return 0;
}

void Supervisor::stopAll() {
  int n = 0;
  for (auto& c : children_)
    if (c.st.state == ChildStatus::State::kRunning) kill(-c.st.pid, SIGTERM), ++n;
  if (n == 0) return;
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.stop_grace_s));
  while (true) {
    bool left = false;
    for (auto& c : children_) {
      if (c.st.state != ChildStatus::State::kRunning) continue;
      int ws = 0;
      if (waitpid(c.st.pid, &ws, WNOHANG) == c.st.pid) {
        c.st.pid = -1;
        c.st.state = ChildStatus::State::kDone;
        c.st.last_exit = describeExit(ws);
      } else {
        left = true;
      }
    }
    if (!left) break;
    if (Clock::now() >= until) {
      for (auto& c : children_) {
        if (c.st.state != ChildStatus::State::kRunning) continue;
        log_ << "laflector-site: " << c.spec.name << " did not stop within " << fixed1(options_.stop_grace_s)
             << " s: SIGKILL" << std::endl;
        kill(-c.st.pid, SIGKILL);
        int ws = 0;
        waitpid(c.st.pid, &ws, 0);
        c.st.pid = -1;
        c.st.state = ChildStatus::State::kDone;
        c.st.last_exit = describeExit(ws);
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  log_ << "laflector-site: stopped " << n << " processes" << std::endl;
}

std::vector<ChildStatus> Supervisor::status() const {
  std::vector<ChildStatus> out;
  for (const auto& c : children_) {
    ChildStatus s = c.st;
    s.up_s = s.state == ChildStatus::State::kRunning ? secondsSince(c.started) : 0.0;
    out.push_back(s);
  }
  return out;
}

std::string Supervisor::statusLine() const {
  std::ostringstream o;
  bool first = true;
  for (const auto& s : status()) {
    o << (first ? "" : ", ") << s.name;
    first = false;
    if (s.state == ChildStatus::State::kRunning) o << " up " << static_cast<int64_t>(s.up_s) << " s";
    if (s.state == ChildStatus::State::kWaiting) o << " waiting to restart";
    if (s.state == ChildStatus::State::kDone) o << " ended (" << s.last_exit << ")";
    if (s.restarts > 0) o << " (restarts " << s.restarts << ", last " << s.last_exit << ")";
  }
  return o.str();
}

void Supervisor::writeStatusFile() const {
  if (options_.status_file.empty()) return;
  nlohmann::json j;
  j["children"] = nlohmann::json::array();
  for (const auto& s : status()) {
    const char* state = s.state == ChildStatus::State::kRunning ? "running"
                        : s.state == ChildStatus::State::kWaiting ? "waiting" : "ended";
    j["children"].push_back({{"name", s.name},
                             {"state", state},
                             {"pid", s.pid},
                             {"restarts", s.restarts},
                             {"up_s", s.up_s},
                             {"last_exit", s.last_exit}});
  }
  const std::string tmp = options_.status_file + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(1) << "\n";
  }
  std::rename(tmp.c_str(), options_.status_file.c_str());  // readers never see half a file
}

}  // namespace laflector::site_runner
