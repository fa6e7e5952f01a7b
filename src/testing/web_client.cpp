#include "testing/web_client.h"

#include "testing/process.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <thread>
#include <stdexcept>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace laflector::testing {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

int64_t wallUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void setTimeouts(tcp::socket& s, double timeout_s) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_s);
  tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(s.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

tcp::endpoint loopback(uint16_t port) { return {asio::ip::make_address("127.0.0.1"), port}; }

}  // namespace

uint16_t servedPort(BackgroundProcess& p, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    const std::string out = p.output();
    const std::regex re("serving http://[^ ]*:([0-9]+)/");
    std::smatch m;
    if (std::regex_search(out, m, re)) return static_cast<uint16_t>(std::stoi(m[1]));
    if (!p.running()) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

HttpResult httpGet(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers,
                   double timeout_s) {
  HttpResult out;
  asio::io_context ioc;
  tcp::socket s(ioc);
  beast::error_code ec;
  s.connect(loopback(port), ec);
  if (ec) return out;
  setTimeouts(s, timeout_s);
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  for (const auto& [k, v] : headers) req.set(k, v);
  req.keep_alive(false);
  http::write(s, req, ec);
  if (ec) return out;
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(s, buf, res, ec);
  if (ec && ec != http::error::end_of_stream) return out;
  out.status = static_cast<int>(res.result_int());
  out.body = res.body();
  for (const auto& f : res) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out.headers[name] = std::string(f.value());
  }
  return out;
}

std::string rawExchange(uint16_t port, const std::string& bytes, double timeout_s, bool until_header_end) {
  // POSIX calls: asio's blocking reads retry through SO_RCVTIMEO, these give up.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return {};
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_s);
  tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    const auto t0 = std::chrono::steady_clock::now();
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
      if (until_header_end && out.find("\r\n\r\n") != std::string::npos) break;
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) break;
    }
  }
  ::close(fd);
  return out;
}

struct WsClient::Impl {
  asio::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
};

WsClient::WsClient(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers)
    : impl_(std::make_unique<Impl>()) {
  auto& ws = impl_->ws;
  ws.next_layer().connect(loopback(port));
  ws.next_layer().set_option(tcp::no_delay(true));
  ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
    for (const auto& [k, v] : headers) req.set(k, v);
  }));
  ws.read_message_max(64 * 1024 * 1024);
  websocket::response_type res;
  beast::error_code ec;
  ws.handshake(res, "127.0.0.1:" + std::to_string(port), target, ec);
  if (ec) throw std::runtime_error("WebSocket handshake refused: HTTP " + std::to_string(res.result_int()));
  reader_ = std::thread([this] {
    beast::flat_buffer buf;
    for (;;) {
      beast::error_code e;
      impl_->ws.read(buf, e);
      if (e) break;
      Message m{beast::buffers_to_string(buf.data()), wallUs()};
      buf.consume(buf.size());
      ++received_;
      {
        std::lock_guard<std::mutex> lock(m_);
        queue_.push_back(std::move(m));
      }
      cv_.notify_all();
    }
    closed_ = true;
    cv_.notify_all();
  });
}

WsClient::~WsClient() {
  ::shutdown(impl_->ws.next_layer().native_handle(), SHUT_RDWR);  // unblocks the reader
  if (reader_.joinable()) reader_.join();
}

std::optional<WsClient::Message> WsClient::next(double timeout_s) {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_for(lock, std::chrono::microseconds(static_cast<int64_t>(timeout_s * 1e6)),
               [this] { return !queue_.empty() || closed_; });
  if (queue_.empty()) return std::nullopt;
  Message m = std::move(queue_.front());
  queue_.pop_front();
  return m;
}

int wsHandshakeStatus(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers) {
  std::map<std::string, std::string> h = {{"Host", "127.0.0.1:" + std::to_string(port)},
                                          {"Upgrade", "websocket"},
                                          {"Connection", "Upgrade"},
                                          {"Sec-WebSocket-Key", "dGhlIHNhbXBsZSBub25jZQ=="},
                                          {"Sec-WebSocket-Version", "13"}};
  for (const auto& [k, v] : headers) h[k] = v;
  std::string req = "GET " + target + " HTTP/1.1\r\n";
  for (const auto& [k, v] : h) req += k + ": " + v + "\r\n";
  req += "\r\n";
  const std::string res = rawExchange(port, req, 5.0, true);
  if (res.size() < 12 || res.compare(0, 9, "HTTP/1.1 ") != 0) return 0;
  return std::atoi(res.c_str() + 9);
}

}  // namespace laflector::testing
