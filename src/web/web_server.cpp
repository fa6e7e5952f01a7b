#include "web/web_server.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "common/error.h"
#include "common/listen_address.h"

namespace laflector::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;
using Frame = std::shared_ptr<const std::string>;

std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }

/// Equal strings, in time independent of where they differ.
bool sameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Value of `key` in a query string (percent-decoded); nullopt when absent.
std::optional<std::string> queryValue(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view kv = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    const auto eq = kv.find('=');
    if (kv.substr(0, eq) != key) continue;
    std::string out;
    const std::string_view v = eq == std::string_view::npos ? std::string_view() : kv.substr(eq + 1);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] == '%' && i + 2 < v.size() && hexValue(v[i + 1]) >= 0 && hexValue(v[i + 2]) >= 0) {
        out.push_back(static_cast<char>(hexValue(v[i + 1]) * 16 + hexValue(v[i + 2])));
        i += 2;
      } else {
        out.push_back(v[i] == '+' ? ' ' : v[i]);
      }
    }
    return out;
  }
  return std::nullopt;
}

bool isLoopbackHost(std::string_view host_header) {
  std::string h(host_header);
  // Strip the port: "[::1]:8080", "127.0.0.1:8080", "localhost".
  if (!h.empty() && h.front() == '[') {
    const auto close = h.find(']');
    if (close == std::string::npos) return false;
    h = h.substr(1, close - 1);
  } else if (const auto colon = h.rfind(':'); colon != std::string::npos) {
    h = h.substr(0, colon);
  }
  std::transform(h.begin(), h.end(), h.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (h == "localhost") return true;
  beast::error_code ec;
  const auto a = asio::ip::make_address(h, ec);
  return !ec && a.is_loopback();
}

std::string contentType(const std::string& name) {
  const std::string ext = std::filesystem::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

bool flatAssetName(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.size() > 100) return false;
  return std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '-';
  });
}

}  // namespace

ListenAddress parseListen(const std::string& listen) {
  const laflector::ListenAddress parsed = laflector::parseListenAddress(listen, "--listen");
  const std::string host = parsed.host == "localhost" ? "127.0.0.1" : parsed.host;
  beast::error_code ec;
  const auto addr = asio::ip::make_address(host, ec);
  if (ec) throw ConfigError("--listen '" + listen + "': '" + host + "' is not an IP address (expected HOST:PORT, e.g. 127.0.0.1:8080)");
  return {addr.to_string(), static_cast<uint16_t>(parsed.port), addr.is_loopback()};
}

void checkSecurity(const WebServerOptions& o) {
  const ListenAddress a = parseListen(o.listen);
  checkAccessToken(o.token, "--token");
  if (!a.loopback && o.token.empty())
    throw ConfigError("--listen " + o.listen +
                      " is reachable from other machines: give --token TOKEN too (clients then open "
                      "http://HOST:PORT/?token=TOKEN), or listen on 127.0.0.1");
  if (o.max_queued_frames < 2) throw ConfigError("web server: max_queued_frames must be at least 2");
  if (o.max_clients < 1) throw ConfigError("web server: max_clients must be at least 1");
}

struct WebServer::Impl {
  const WebServerOptions o;
  // Touched on the I/O thread only.
  std::map<std::string, Frame> docs;
  class WsSession;
  std::vector<std::weak_ptr<WsSession>> sessions;
  // Counters, read from any thread.
  std::atomic<int64_t> http_requests{0}, http_refused{0}, ws_clients{0}, ws_sent{0}, ws_dropped{0};

  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;

  explicit Impl(const WebServerOptions& options) : o(options) {}

  // ---- WebSocket client ----
  class WsSession : public std::enable_shared_from_this<WsSession> {
   public:
    WsSession(tcp::socket&& s, Impl& impl) : ws_(std::move(s)), impl_(impl) {}
    ~WsSession() {
      if (counted_) --impl_.ws_clients;
    }
    void run(Request req) {
      req_ = std::move(req);  // kept until the handshake is done
      websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
      t.idle_timeout = std::chrono::seconds(60);
      t.keep_alive_pings = true;
      ws_.set_option(t);
      ws_.set_option(websocket::stream_base::decorator(
          [](websocket::response_type& res) { res.set(http::field::server, "laflector-web"); }));
      ws_.read_message_max(4096);
      ws_.text(true);
      ws_.async_accept(req_, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
    }
    void send(const Frame& f) {
      // Bounded queue: a slow client loses its oldest frames (not the one being written).
      while (queue_.size() >= impl_.o.max_queued_frames) {
        const std::size_t drop = writing_ ? 1 : 0;
        if (drop >= queue_.size()) break;
        queue_.erase(queue_.begin() + static_cast<long>(drop));
        ++impl_.ws_dropped;
      }
      queue_.push_back(f);
      if (!writing_) doWrite();
    }

   private:
    void onAccept(beast::error_code ec) {
      if (ec) return;
      counted_ = true;
      ++impl_.ws_clients;
      impl_.sessions.push_back(weak_from_this());
      if (auto it = impl_.docs.find("/api/state"); it != impl_.docs.end()) send(it->second);
      doRead();
    }
    void doRead() {
      // Nothing a client says matters; reading notices the close.
      ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return;
        self->in_.consume(self->in_.size());
        self->doRead();
      });
    }
    void doWrite() {
      writing_ = true;
      ws_.async_write(asio::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        self->writing_ = false;
        if (ec) {
          self->queue_.clear();
          return;
        }
        ++self->impl_.ws_sent;
        self->queue_.pop_front();
        if (!self->queue_.empty()) self->doWrite();
      });
    }
    websocket::stream<beast::tcp_stream> ws_;
    Impl& impl_;
    Request req_;
    beast::flat_buffer in_;
    std::deque<Frame> queue_;
    bool writing_ = false;
    bool counted_ = false;
  };

  int64_t liveSessions() {
    sessions.erase(std::remove_if(sessions.begin(), sessions.end(), [](const auto& w) { return w.expired(); }),
                   sessions.end());
    return static_cast<int64_t>(sessions.size());
  }

  // ---- HTTP ----
  Response reply(const Request& req, http::status status, std::string body, const std::string& type) {
    Response res{status, req.version()};
    res.set(http::field::server, "laflector-web");
    res.set(http::field::content_type, type);
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.set("X-Frame-Options", "DENY");
    res.set("Referrer-Policy", "no-referrer");
    res.set("Content-Security-Policy",
            "default-src 'self'; connect-src 'self'; img-src 'self' data:; frame-ancestors 'none'");
    if (status == http::status::method_not_allowed) res.set(http::field::allow, "GET");
    res.keep_alive(req.keep_alive() && static_cast<int>(status) < 400);
    res.body() = std::move(body);
    res.prepare_payload();
    ++http_requests;
    if (static_cast<int>(status) >= 400) ++http_refused;
    return res;
  }
  Response error(const Request& req, http::status status, const std::string& why) {
    return reply(req, status, std::to_string(static_cast<int>(status)) + " " + why + "\n", "text/plain; charset=utf-8");
  }

  /// Token and Host checks; an error response when refused.
  std::optional<Response> refuse(const Request& req, std::string_view query) {
    if (!o.token.empty()) {
      std::string given;
      if (auto q = queryValue(query, "token")) given = *q;
      const std::string_view auth = sv(req[http::field::authorization]);
      if (given.empty() && auth.size() > 7 && auth.substr(0, 7) == "Bearer ") given = std::string(auth.substr(7));
      if (!sameSecret(given, o.token))
        return error(req, http::status::unauthorized, "a token is required: ?token=TOKEN or Authorization: Bearer TOKEN");
    } else if (!isLoopbackHost(sv(req[http::field::host]))) {
      return error(req, http::status::forbidden, "Host must be a loopback address (listening without a token)");
    }
    return std::nullopt;
  }

  Response handle(const Request& req) {
    if (req.method() != http::verb::get) return error(req, http::status::method_not_allowed, "only GET is served");
    const std::string_view target(req.target().data(), req.target().size());
    if (target.empty() || target.front() != '/') return error(req, http::status::bad_request, "bad target");
    const auto qm = target.find('?');
    const std::string path(target.substr(0, qm));
    const std::string_view query = qm == std::string_view::npos ? std::string_view() : target.substr(qm + 1);
    if (auto r = refuse(req, query)) return std::move(*r);
    if (path == "/ws") return error(req, http::status::upgrade_required, "/ws is a WebSocket");
    if (path.rfind("/api/", 0) == 0) {
      if (path == "/api/state" && !docs.count(path)) return reply(req, http::status::ok, "{}", "application/json");
      const auto it = docs.find(path);
      if (it == docs.end()) return error(req, http::status::not_found, "no such document");
      return reply(req, http::status::ok, *it->second, "application/json");
    }
    const std::string name = path == "/" ? "index.html" : path.substr(1);
    if (!flatAssetName(name)) return error(req, http::status::not_found, "no such file");
    const std::filesystem::path file = std::filesystem::path(o.asset_dir) / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return error(req, http::status::not_found, "no such file");
    std::ifstream in(file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in && !in.eof()) return error(req, http::status::internal_server_error, "cannot read the file");
    return reply(req, http::status::ok, ss.str(), contentType(name));
  }

  class HttpSession : public std::enable_shared_from_this<HttpSession> {
   public:
    HttpSession(tcp::socket&& s, Impl& impl) : stream_(std::move(s)), impl_(impl) {}
    void run() { asio::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::doRead, shared_from_this())); }

   private:
    void doRead() {
      parser_.emplace();
      parser_->header_limit(8 * 1024);
      parser_->body_limit(1024);
      stream_.expires_after(std::chrono::milliseconds(static_cast<int64_t>(impl_.o.request_timeout_s * 1000)));
      http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
    }
    void onRead(beast::error_code ec, std::size_t) {
      if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == asio::error::operation_aborted ||
          ec == asio::error::connection_reset || ec == asio::error::eof) {
        close();
        return;
      }
      if (ec) {
        // Malformed request: say so and close (the stream cannot be resynchronised).
        Request dummy;
        dummy.version(11);
        dummy.keep_alive(false);
        http::status st = http::status::bad_request;
        if (ec == http::error::header_limit) st = http::status::request_header_fields_too_large;
        if (ec == http::error::body_limit) st = http::status::payload_too_large;
        write(impl_.error(dummy, st, "malformed request (" + ec.message() + ")"), true);
        return;
      }
      Request req = parser_->release();
      if (websocket::is_upgrade(req)) {
        upgrade(std::move(req));
        return;
      }
      Response res = impl_.handle(req);
      const bool close_after = !res.keep_alive();
      write(std::move(res), close_after);
    }
    void upgrade(Request req) {
      const std::string_view target(req.target().data(), req.target().size());
      const auto qm = target.find('?');
      const std::string_view query = qm == std::string_view::npos ? std::string_view() : target.substr(qm + 1);
      if (target.substr(0, qm) != "/ws") return write(impl_.error(req, http::status::not_found, "WebSocket only at /ws"), true);
      if (auto r = impl_.refuse(req, query)) return write(std::move(*r), true);
      // A page of another origin must not read the dashboard (cross-site WebSocket hijacking).
      const std::string_view origin = sv(req[http::field::origin]);
      if (!origin.empty() && origin != "http://" + std::string(sv(req[http::field::host])))
        return write(impl_.error(req, http::status::forbidden, "WebSocket from another origin"), true);
      if (impl_.liveSessions() >= impl_.o.max_clients)
        return write(impl_.error(req, http::status::service_unavailable, "too many clients"), true);
      stream_.expires_never();
      ++impl_.http_requests;
      std::make_shared<WsSession>(stream_.release_socket(), impl_)->run(std::move(req));
    }
    void write(Response res, bool close_after) {
      auto r = std::make_shared<Response>(std::move(res));
      http::async_write(stream_, *r, [self = shared_from_this(), r, close_after](beast::error_code ec, std::size_t) {
        if (ec || close_after) {
          self->close();
          return;
        }
        self->doRead();
      });
    }
    void close() {
      beast::error_code ec;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    }
    beast::tcp_stream stream_;
    Impl& impl_;
    beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::string_body>> parser_;
  };

  void doAccept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) {
        beast::error_code ignored;
        socket.set_option(tcp::no_delay(true), ignored);  // frames leave at once
        std::make_shared<HttpSession>(std::move(socket), *this)->run();
      }
      doAccept();
    });
  }
};

WebServer::WebServer(const WebServerOptions& options) : impl_(std::make_unique<Impl>(options)) {
  checkSecurity(options);
  const ListenAddress a = parseListen(options.listen);
  const tcp::endpoint ep(asio::ip::make_address(a.host), a.port);
  beast::error_code ec;
  auto& acc = impl_->acceptor;
  acc.open(ep.protocol(), ec);
  if (!ec) acc.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acc.bind(ep, ec);
  if (!ec) acc.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw InputError("cannot listen on " + options.listen + ": " + ec.message());
  impl_->doAccept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

WebServer::~WebServer() {
  asio::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
  });
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

uint16_t WebServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void WebServer::setDocument(const std::string& path, std::string json) {
  asio::post(impl_->ioc, [impl = impl_.get(), path, f = std::make_shared<const std::string>(std::move(json))] {
    impl->docs[path] = f;
  });
}

void WebServer::broadcast(std::string json) {
  asio::post(impl_->ioc, [impl = impl_.get(), f = std::make_shared<const std::string>(std::move(json))] {
    impl->docs["/api/state"] = f;
    impl->liveSessions();
    for (const auto& w : impl->sessions)
      if (auto s = w.lock()) s->send(f);
  });
}

WebServerStats WebServer::stats() const {
  WebServerStats s;
  s.http_requests = impl_->http_requests;
  s.http_refused = impl_->http_refused;
  s.ws_clients = impl_->ws_clients;
  s.ws_frames_sent = impl_->ws_sent;
  s.ws_frames_dropped = impl_->ws_dropped;
  return s;
}

}  // namespace laflector::web
