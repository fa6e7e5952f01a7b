#include "testing/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "testing/test_util.h"

namespace laflector::testing {

BackgroundProcess::BackgroundProcess(const std::string& command, const std::string& log_path) : log_path_(log_path) {
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed for: " + command);
  if (pid_ == 0) {
    setpgid(0, 0);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid_, pid_);  // also here: no race with an early stop()
}

BackgroundProcess::~BackgroundProcess() {
  if (pid_ > 0 && !reaped_) stop(SIGKILL, 5.0);
}

bool BackgroundProcess::running() { return wait(0.0) < 0 && !reaped_; }

int BackgroundProcess::wait(double timeout_s) {
  if (reaped_) return exit_code_;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (r < 0) {
      reaped_ = true;
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int BackgroundProcess::stop(int sig, double grace_s) {
  if (!reaped_) kill(-pid_, sig);
  int code = wait(grace_s);
  if (code < 0 && !reaped_) {
    kill(-pid_, SIGKILL);
    code = wait(5.0);
  }
  // Whatever the shell left behind in its group goes too.
  kill(-pid_, SIGKILL);
  return code;
}

std::string BackgroundProcess::output() const { return readFile(log_path_); }

}  // namespace laflector::testing
