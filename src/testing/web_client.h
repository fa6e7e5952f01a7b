#pragma once
/// @file HTTP and WebSocket clients for tests and benchmarks of laflector-web
/// (Boost.Beast, blocking, loopback).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace laflector::testing {

class BackgroundProcess;
/// The port a laflector-web started as `p` serves on (from its line
/// "serving http://HOST:PORT/"); 0 when it exits or says nothing in time.
uint16_t servedPort(BackgroundProcess& p, double timeout_s = 20.0);

struct HttpResult {
  int status = 0;  ///< 0 when there was no answer
  std::string body;
  std::map<std::string, std::string> headers;  ///< lower-case names
};
/// GET http://127.0.0.1:port<target> with extra headers (Host defaults to 127.0.0.1:port).
HttpResult httpGet(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers = {},
                   double timeout_s = 5.0);
/// Sends `bytes` as they are and returns everything the server answers until
/// it closes the connection or `timeout_s` passes (or, with
/// `until_header_end`, the end of the response's header).
std::string rawExchange(uint16_t port, const std::string& bytes, double timeout_s = 5.0, bool until_header_end = false);

/// A WebSocket client that reads in a thread and stamps each message with
/// the wall time it arrived.
class WsClient {
 public:
  struct Message {
    std::string text;
    int64_t recv_wall_us = 0;
  };
  /// Connects to ws://127.0.0.1:port<target>; throws std::runtime_error with
  /// the HTTP status when the handshake is refused (handshakeStatus()).
  WsClient(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers = {});
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;
  /// The next message, or nullopt after `timeout_s` (or when the server closed).
  std::optional<Message> next(double timeout_s);
  int64_t received() const { return received_; }
  bool closed() const { return closed_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Message> queue_;
  std::atomic<int64_t> received_{0};
  std::atomic<bool> closed_{false};
  std::thread reader_;
};

/// The HTTP status a WebSocket handshake gets (101 when accepted).
int wsHandshakeStatus(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers = {});

}  // namespace laflector::testing
