#include "mqtt/mqtt_sink.h"

#include <mosquitto.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include "common/error.h"

namespace laflector::mqtt {

MqttOptions parseMqttUrl(const std::string& url, MqttOptions o) {
  const std::string scheme = "mqtt://";
  if (url.compare(0, scheme.size(), scheme) != 0)
    throw ConfigError("MQTT URL '" + url + "': expected mqtt://host[:port][/prefix]");
  std::string rest = url.substr(scheme.size());
  const auto slash = rest.find('/');
  if (slash != std::string::npos) {
    std::string prefix = rest.substr(slash + 1);
    while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
    if (prefix.find_first_of("+#") != std::string::npos)
      throw ConfigError("MQTT URL '" + url + "': the topic prefix cannot hold the wildcards + or #");
    if (!prefix.empty()) o.prefix = prefix;
    rest = rest.substr(0, slash);
  }
  const auto colon = rest.rfind(':');
  if (colon != std::string::npos) {
    try {
      std::size_t used = 0;
      o.port = std::stoi(rest.substr(colon + 1), &used);
      if (used != rest.size() - colon - 1) throw ConfigError("");
    } catch (const std::exception&) {
      throw ConfigError("MQTT URL '" + url + "': bad port");
    }
    rest = rest.substr(0, colon);
  }
  if (rest.empty() || o.port <= 0 || o.port > 65535) throw ConfigError("MQTT URL '" + url + "': bad host or port");
  o.host = rest;
  return o;
}

namespace {

void libInit() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });
}

struct Item {
  std::string topic, payload;
  bool retain = false;
  bool resent = false;
};

}  // namespace

struct MqttSink::Impl {
  const MqttOptions opt;
  mutable std::mutex mu;
  std::condition_variable cv;       // wakes the worker while it is not connected
  std::condition_variable drained;  // wakes flush()
  std::deque<Item> queue;           // not yet published (front = oldest)
  std::map<int, Item> inflight;     // published, waiting for PUBACK, by message id
  bool stop = false;
  bool connected = false;           // CONNACK accepted on the current connection
  bool refused = false;             // CONNACK refused on the current connection
  Stats stats;
  std::string client_id;
  std::thread worker;

  explicit Impl(MqttOptions o) : opt(std::move(o)) {
    libInit();
    client_id = opt.client_id.empty() ? "laflector-" + std::to_string(getpid()) : opt.client_id;
    worker = std::thread([this] { run(); });
  }

  // libmosquitto callbacks: they run inside mosquitto_loop(), on the worker.
  static void onConnect(mosquitto*, void* self, int rc) {
    auto* s = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lk(s->mu);
    if (rc == 0) {
      s->connected = true;
      ++s->stats.connects;
    } else {
      s->refused = true;
      s->stats.last_error = std::string("broker refused the connection: ") + mosquitto_connack_string(rc);
    }
  }
  static void onDisconnect(mosquitto*, void* self, int) {
    auto* s = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lk(s->mu);
    s->connected = false;
  }
  static void onPublish(mosquitto*, void* self, int mid) {
    auto* s = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lk(s->mu);
    if (s->inflight.erase(mid) > 0) ++s->stats.delivered;
    if (s->queue.empty() && s->inflight.empty()) s->drained.notify_all();
  }

  /// A new client for every connection: what the last one had in flight is
  /// back in our queue, so libmosquitto never re-sends on its own and the
  /// queue stays the one place a message waits.
  mosquitto* newClient() {
    mosquitto* m = mosquitto_new(client_id.c_str(), true, this);
    if (!m) return nullptr;
    mosquitto_connect_callback_set(m, &Impl::onConnect);
    mosquitto_disconnect_callback_set(m, &Impl::onDisconnect);
    mosquitto_publish_callback_set(m, &Impl::onPublish);
    mosquitto_int_option(m, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    if (!opt.will_topic.empty())
      mosquitto_will_set(m, opt.will_topic.c_str(), static_cast<int>(opt.will_payload.size()), opt.will_payload.data(),
                         opt.qos, true);
    return m;
  }

  /// Connection lost: in-flight messages go back to the front of the queue, oldest first.
  void requeueInflight() {
    std::lock_guard<std::mutex> lk(mu);
    connected = false;
    for (auto it = inflight.rbegin(); it != inflight.rend(); ++it) {
      it->second.resent = true;
      queue.push_front(std::move(it->second));
    }
    inflight.clear();
  }

  void setError(const std::string& e) {
    std::lock_guard<std::mutex> lk(mu);
    stats.last_error = e;
  }

  bool stopNow(std::chrono::steady_clock::time_point deadline) {
    std::lock_guard<std::mutex> lk(mu);
    return stop && ((queue.empty() && inflight.empty()) || std::chrono::steady_clock::now() >= deadline);
  }

  void run() {
    using clock = std::chrono::steady_clock;
    int backoff_ms = opt.retry_initial_ms;
    clock::time_point deadline = clock::time_point::max();
    auto noteStop = [&] {
      std::lock_guard<std::mutex> lk(mu);
      if (stop && deadline == clock::time_point::max()) deadline = clock::now() + std::chrono::seconds(2);
    };
    while (true) {
      noteStop();
      if (stopNow(deadline)) return;
      // Connect (a fresh client each time).
      mosquitto* m = newClient();
      if (!m) {
        setError("mosquitto_new failed");
        return;
      }
      {
        std::lock_guard<std::mutex> lk(mu);
        refused = false;
      }
      int rc = mosquitto_connect(m, opt.host.c_str(), opt.port, opt.keepalive_s);
      bool up = false;
      if (rc == MOSQ_ERR_SUCCESS) {
        const auto until = clock::now() + std::chrono::seconds(3);  // CONNACK
        while (clock::now() < until && (rc = mosquitto_loop(m, 50, 1)) == MOSQ_ERR_SUCCESS) {
          std::lock_guard<std::mutex> lk(mu);
          if (connected || refused) break;
        }
        std::lock_guard<std::mutex> lk(mu);
        up = connected;
      } else {
        setError("connect to " + opt.host + ":" + std::to_string(opt.port) + ": " +
                 (rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno)) : std::string(mosquitto_strerror(rc))));
      }
      if (up) {
        backoff_ms = opt.retry_initial_ms;
        serve(m, deadline, noteStop);
        {
          std::lock_guard<std::mutex> lk(mu);
          if (connected) {
            connected = false;  // serve() returned at stop with the link up
          } else {
            ++stats.disconnects;
          }
        }
        mosquitto_disconnect(m);
      }
      mosquitto_destroy(m);
      requeueInflight();
      noteStop();
      if (stopNow(deadline)) return;
      if (!up) {
        std::unique_lock<std::mutex> lk(mu);
        cv.wait_for(lk, std::chrono::milliseconds(backoff_ms), [&] { return stop; });
        backoff_ms = std::min(opt.retry_max_ms, backoff_ms * 2);
      }
    }
  }

  /// Publishes from the queue while connected; returns when the connection
  /// is lost, or at stop once everything is acknowledged (or the deadline).
  template <class NoteStop>
  void serve(mosquitto* m, std::chrono::steady_clock::time_point& deadline, NoteStop& noteStop) {
    while (true) {
      noteStop();
      {
        std::lock_guard<std::mutex> lk(mu);
        if (!connected) return;
        if (stop && ((queue.empty() && inflight.empty()) || std::chrono::steady_clock::now() >= deadline)) return;
      }
      while (true) {
        Item item;
        {
          std::lock_guard<std::mutex> lk(mu);
          if (queue.empty() || static_cast<int>(inflight.size()) >= opt.max_inflight) break;
          item = std::move(queue.front());
          queue.pop_front();
        }
        int mid = 0;
        const int rc = mosquitto_publish(m, &mid, item.topic.c_str(), static_cast<int>(item.payload.size()),
                                         item.payload.data(), opt.qos, item.retain);
        std::lock_guard<std::mutex> lk(mu);
        if (rc != MOSQ_ERR_SUCCESS) {
          stats.last_error = std::string("publish: ") + mosquitto_strerror(rc);
          queue.push_front(std::move(item));
          connected = false;
          return;
        }
        if (item.resent) ++stats.resent;
        if (opt.qos == 0) {
          ++stats.delivered;  // no acknowledgement at QoS 0
        } else {
          inflight.emplace(mid, std::move(item));
        }
      }
      const int rc = mosquitto_loop(m, 20, 1);
      if (rc != MOSQ_ERR_SUCCESS) {
        std::lock_guard<std::mutex> lk(mu);
        stats.last_error = std::string("connection lost: ") + mosquitto_strerror(rc);
        connected = false;
        return;
      }
    }
  }
};

MqttSink::MqttSink(MqttOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

MqttSink::~MqttSink() {
  {
    std::lock_guard<std::mutex> lk(impl_->mu);
    impl_->stop = true;
  }
  impl_->cv.notify_all();
  impl_->worker.join();
}

void MqttSink::publish(const std::string& topic, std::string payload, bool retain) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  ++impl_->stats.enqueued;
  impl_->queue.push_back({topic, std::move(payload), retain, false});
  while (impl_->queue.size() + impl_->inflight.size() > impl_->opt.queue_capacity && !impl_->queue.empty()) {
    impl_->queue.pop_front();
    ++impl_->stats.dropped_overflow;
  }
}

bool MqttSink::flush(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lk(impl_->mu);
  return impl_->drained.wait_for(lk, timeout, [&] { return impl_->queue.empty() && impl_->inflight.empty(); });
}

MqttSink::Stats MqttSink::stats() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  Stats s = impl_->stats;
  s.pending = static_cast<int64_t>(impl_->queue.size() + impl_->inflight.size());
  s.connected = impl_->connected;
  return s;
}

std::string MqttSink::summary() const {
  const Stats s = stats();
  return "delivered " + std::to_string(s.delivered) + ", pending " + std::to_string(s.pending) + ", dropped " +
         std::to_string(s.dropped_overflow) + " (queue full), reconnects " +
         std::to_string(std::max<int64_t>(0, s.connects - 1)) + ", resent " + std::to_string(s.resent);
}

const MqttOptions& MqttSink::options() const { return impl_->opt; }

bool SequenceDedup::accept(const std::string& topic, int64_t run, int64_t seq) {
  constexpr int64_t kWindow = 4096;  // how far back a repeat is recognised one by one
  auto& seen = seen_[{topic, run}];
  const int64_t newest = seen.empty() ? -1 : *seen.rbegin();
  if (seq <= newest - kWindow || !seen.insert(seq).second) {
    ++duplicates_;
    return false;
  }
  while (!seen.empty() && *seen.begin() <= *seen.rbegin() - kWindow) seen.erase(seen.begin());
  return true;
}

}  // namespace laflector::mqtt
