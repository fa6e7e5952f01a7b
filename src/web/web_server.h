#pragma once
/// @file The dashboard's HTTP and WebSocket server (Boost.Beast, one I/O
/// thread). Read-only: GET only, no endpoint changes anything.
///   GET /            the page (index.html from the asset folder)
///   GET /<file>      a file of the asset folder (flat names only: [A-Za-z0-9_-.])
///   GET /api/<name>  a JSON document set with setDocument("/api/<name>", ...);
///                    /api/state is the last broadcast()
///   GET /ws          WebSocket: every broadcast() as one text frame, the last
///                    one first on connect; a slow client loses its oldest
///                    queued frames (counted), never blocks the others
/// Security: a non-loopback listen address needs a token; with a token every
/// request needs it (`?token=` or `Authorization: Bearer`), else 401. Without
/// a token the Host header must name a loopback address (no DNS rebinding).
/// A WebSocket upgrade from a page of another origin is refused (403).
/// Malformed requests get 4xx and the connection is closed.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace laflector::web {

struct WebServerOptions {
  std::string listen = "127.0.0.1:8080";  ///< HOST:PORT (IP literal or localhost); port 0 = any free one
  std::string token;                      ///< required for a non-loopback listen; [A-Za-z0-9._~-], 8+ chars
  std::string asset_dir;                  ///< the page's files (webAssetDir())
  std::size_t max_queued_frames = 16;     ///< per WebSocket client (>= 2)
  int max_clients = 32;                   ///< WebSocket clients at once; more get 503
  double request_timeout_s = 30.0;        ///< an HTTP request must arrive within this [s]
};

struct ListenAddress {
  std::string host;  ///< an IP literal
  uint16_t port = 0;
  bool loopback = false;
};
/// Parses HOST:PORT by LaFlector's one listen rule (common/listen_address.h:
/// "127.0.0.1:8080", "[::1]:0", "localhost:80", "0.0.0.0:8080", ":8080" and
/// "8080" on 127.0.0.1), then requires an IP literal or localhost;
/// ConfigError naming the value otherwise.
ListenAddress parseListen(const std::string& listen);
/// Throws ConfigError when the options are not allowed (a non-loopback listen
/// without a token, a token with characters that need escaping or too short).
void checkSecurity(const WebServerOptions& options);

struct WebServerStats {
  int64_t http_requests = 0;   ///< answered, any status
  int64_t http_refused = 0;    ///< answered 4xx/5xx
  int64_t ws_clients = 0;      ///< connected now
  int64_t ws_frames_sent = 0;
  int64_t ws_frames_dropped = 0;  ///< oldest frames dropped for slow clients
};

class WebServer {
 public:
  /// Binds and starts serving; ConfigError (checkSecurity) or InputError
  /// (cannot bind) otherwise.
  explicit WebServer(const WebServerOptions& options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  uint16_t port() const;  ///< the bound port
  /// Sets a JSON document served at `path` (e.g. "/api/site"). Thread-safe.
  void setDocument(const std::string& path, std::string json);
  /// Sends `json` to every WebSocket client and serves it as /api/state. Thread-safe.
  void broadcast(std::string json);
  WebServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laflector::web
