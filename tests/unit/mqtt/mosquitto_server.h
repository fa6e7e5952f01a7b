#pragma once
// A real mosquitto broker on 127.0.0.1 for tests (own config, persistence
// folder and free port), and a libmosquitto subscriber that keeps a
// persistent session (clean_session = false, QoS 1) so that what the broker
// queued for it survives a broker restart.
#include <mosquitto.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "testing/process.h"
#include "testing/test_util.h"

namespace laflector::mqtt_test {

inline int freeTcpPort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

inline std::string mosquittoBinary() {
  for (const char* p : {"/usr/sbin/mosquitto", "/usr/bin/mosquitto"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

inline bool canConnect(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

class MosquittoServer {
 public:
  MosquittoServer() : dir_(testing::makeTempDir("mosquitto")), port_(freeTcpPort()) {
    ::chmod(dir_.c_str(), 0777);  // mosquitto started as root drops to its own user
    std::ofstream f(dir_ + "/mosquitto.conf");
    f << "listener " << port_ << " 127.0.0.1\n"
      << "allow_anonymous true\n"
      << "persistence true\n"
      << "persistence_location " << dir_ << "/\n"
      << "autosave_interval 0\n"
      << "max_queued_messages 100000\n"
      << "log_dest stderr\n";
  }
  int port() const { return port_; }
  /// Starts it and waits until the port accepts connections.
  bool start() {
    proc_ = std::make_unique<testing::BackgroundProcess>(
        "exec " + mosquittoBinary() + " -c " + dir_ + "/mosquitto.conf", dir_ + "/mosquitto." + std::to_string(starts_++) + ".log");
    for (int i = 0; i < 200; ++i) {
      if (canConnect(port_)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  /// SIGTERM: mosquitto saves its persistence file and exits.
  void stop() {
    if (proc_) proc_->stop(SIGTERM, 5.0);
    proc_.reset();
  }
  std::string log() const { return testing::readFile(dir_ + "/mosquitto.0.log") + testing::readFile(dir_ + "/mosquitto.1.log"); }

 private:
  std::string dir_;
  int port_;
  int starts_ = 0;
  std::unique_ptr<testing::BackgroundProcess> proc_;
};

/// Messages as they arrived, on the libmosquitto network thread.
class Subscriber {
 public:
  struct Message {
    std::string topic, payload;
  };
  Subscriber(int port, const std::string& filter, const std::string& client_id) : filter_(filter) {
    mosquitto_lib_init();
    m_ = mosquitto_new(client_id.c_str(), false, this);  // persistent session
    mosquitto_connect_callback_set(m_, [](mosquitto* m, void* self, int rc) {
      auto* s = static_cast<Subscriber*>(self);
      if (rc == 0) mosquitto_subscribe(m, nullptr, s->filter_.c_str(), 1);
      std::lock_guard<std::mutex> lk(s->mu_);
      ++s->connects_;
    });
    mosquitto_message_callback_set(m_, [](mosquitto*, void* self, const mosquitto_message* msg) {
      auto* s = static_cast<Subscriber*>(self);
      std::lock_guard<std::mutex> lk(s->mu_);
      s->messages_.push_back({msg->topic, std::string(static_cast<const char*>(msg->payload), msg->payloadlen)});
    });
    mosquitto_reconnect_delay_set(m_, 1, 1, false);
    mosquitto_connect(m_, "127.0.0.1", port, 5);
    mosquitto_loop_start(m_);
  }
  ~Subscriber() {
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, true);
    mosquitto_destroy(m_);
  }
  std::vector<Message> messages() const {
    std::lock_guard<std::mutex> lk(mu_);
    return messages_;
  }
  int connects() const {
    std::lock_guard<std::mutex> lk(mu_);
    return connects_;
  }

 private:
  std::string filter_;
  mosquitto* m_ = nullptr;
  mutable std::mutex mu_;
  std::vector<Message> messages_;
  int connects_ = 0;
};

}  // namespace laflector::mqtt_test
