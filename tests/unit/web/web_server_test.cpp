// The dashboard server over real sockets: documents and the page over HTTP,
// every broadcast over /ws in order, the token, and bad requests answered
// 4xx without taking the server down.
#include "web/web_server.h"

#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "common/error.h"
#include "testing/test_util.h"
#include "testing/web_client.h"

namespace laflector::web {
namespace {

using testing::httpGet;
using testing::rawExchange;
using testing::WsClient;
using testing::wsHandshakeStatus;

std::string assetDir() {
  const std::string dir = testing::makeTempDir("web_assets");
  std::ofstream(dir + "/index.html") << "<html>dashboard</html>";
  std::ofstream(dir + "/app.js") << "let x = 1;";
  std::ofstream(dir + "/.secret") << "hidden";
  return dir;
}

/// Polls GET until the body is `want` (documents are set on the server's thread).
bool bodyBecomes(uint16_t port, const std::string& target, const std::string& want) {
  for (int i = 0; i < 200; ++i) {
    if (httpGet(port, target).body == want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(WebServerTest, ServesThePageDocumentsAndEveryBroadcastInOrder) {
  WebServerOptions o;
  o.listen = "127.0.0.1:0";
  o.asset_dir = assetDir();
  o.max_queued_frames = 64;  // the burst below is 49 frames; a slow client's drops are tested below
  WebServer server(o);
  const uint16_t port = server.port();
  ASSERT_GT(port, 0);
  auto r = httpGet(port, "/");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "<html>dashboard</html>");
  EXPECT_EQ(r.headers["content-type"], "text/html; charset=utf-8");
  EXPECT_EQ(r.headers["x-content-type-options"], "nosniff");
  r = httpGet(port, "/app.js");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.headers["content-type"], "text/javascript; charset=utf-8");
  EXPECT_EQ(httpGet(port, "/api/state").body, "{}");  // before the first broadcast

  server.setDocument("/api/site", R"({"name":"office"})");
  EXPECT_TRUE(bodyBecomes(port, "/api/site", R"({"name":"office"})"));
  EXPECT_EQ(httpGet(port, "/api/site").headers["content-type"], "application/json");
  server.broadcast(R"({"seq":1})");
  EXPECT_TRUE(bodyBecomes(port, "/api/state", R"({"seq":1})"));

  WsClient ws(port, "/ws");
  auto m = ws.next(5);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->text, R"({"seq":1})");  // the last state first
  for (int i = 2; i <= 50; ++i) server.broadcast("{\"seq\":" + std::to_string(i) + "}");
  for (int i = 2; i <= 50; ++i) {
    m = ws.next(5);
    ASSERT_TRUE(m) << "frame " << i;
    EXPECT_EQ(m->text, "{\"seq\":" + std::to_string(i) + "}");
  }
  EXPECT_FALSE(ws.next(0.2));  // nothing more, nothing doubled
  EXPECT_EQ(httpGet(port, "/api/state").body, R"({"seq":50})");
  EXPECT_EQ(server.stats().ws_clients, 1);
  EXPECT_EQ(server.stats().ws_frames_sent, 50);
}

TEST(WebServerTest, BadRequestsGet4xxAndTheServerKeepsServing) {
  WebServerOptions o;
  o.listen = "127.0.0.1:0";
  o.asset_dir = assetDir();
  o.request_timeout_s = 0.5;
  WebServer server(o);
  const uint16_t port = server.port();
  const auto status = [&](const std::string& raw) { return rawExchange(port, raw).substr(0, 12); };
  EXPECT_EQ(status("POST / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n\r\n"), "HTTP/1.1 405");
  EXPECT_EQ(status("DELETE /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"), "HTTP/1.1 405");
  EXPECT_EQ(httpGet(port, "/../etc/passwd").status, 404);
  EXPECT_EQ(httpGet(port, "/%2e%2e/etc/passwd").status, 404);
  EXPECT_EQ(httpGet(port, "/.secret").status, 404);
  EXPECT_EQ(httpGet(port, "/sub/app.js").status, 404);
  EXPECT_EQ(httpGet(port, "/nope.js").status, 404);
  EXPECT_EQ(httpGet(port, "/api/nope").status, 404);
  EXPECT_EQ(httpGet(port, "/ws").status, 426);  // not an upgrade
  EXPECT_EQ(status("BLAH\r\n\r\n"), "HTTP/1.1 400");
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(9000, 'a') + "\r\n\r\n"),
            "HTTP/1.1 431");
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 5000\r\n\r\n" + std::string(5000, 'x')),
            "HTTP/1.1 413");
  EXPECT_EQ(status(std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) + std::string(200, '\0')),
            "HTTP/1.1 400");  // a TLS hello
  // Another site's page must not read the dashboard (DNS rebinding, cross-site WebSocket).
  EXPECT_EQ(httpGet(port, "/api/state", {{"Host", "evil.example:80"}}).status, 403);
  EXPECT_EQ(httpGet(port, "/", {{"Host", "localhost:" + std::to_string(port)}}).status, 200);
  EXPECT_EQ(wsHandshakeStatus(port, "/ws", {{"Origin", "http://evil.example"}}), 403);
  EXPECT_EQ(wsHandshakeStatus(port, "/ws", {{"Origin", "http://127.0.0.1:" + std::to_string(port)}}), 101);
  EXPECT_EQ(wsHandshakeStatus(port, "/elsewhere"), 404);
  // A client that connects and never sends a whole request is dropped, not waited for forever.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rawExchange(port, "GET / HTTP/1.1\r\n", 5.0), "");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
  EXPECT_EQ(httpGet(port, "/").status, 200);
  EXPECT_GE(server.stats().http_refused, 14);
}

TEST(WebServerTest, WithATokenEveryRequestNeedsIt) {
  WebServerOptions o;
  o.listen = "127.0.0.1:0";
  o.token = "s3cret-token";
  o.asset_dir = assetDir();
  WebServer server(o);
  const uint16_t port = server.port();
  EXPECT_EQ(httpGet(port, "/").status, 401);
  EXPECT_EQ(httpGet(port, "/api/state").status, 401);
  EXPECT_EQ(httpGet(port, "/api/state?token=wrong-token!").status, 401);
  EXPECT_EQ(httpGet(port, "/api/state?token=s3cret-toke").status, 401);
  EXPECT_EQ(httpGet(port, "/?token=s3cret-token").status, 200);
  EXPECT_EQ(httpGet(port, "/api/state?x=1&token=s3cret-token").status, 200);
  EXPECT_EQ(httpGet(port, "/app.js", {{"Authorization", "Bearer s3cret-token"}}).status, 200);
  EXPECT_EQ(httpGet(port, "/app.js", {{"Authorization", "Bearer nope"}}).status, 401);
  EXPECT_EQ(wsHandshakeStatus(port, "/ws"), 401);
  EXPECT_EQ(wsHandshakeStatus(port, "/ws?token=s3cret-token"), 101);
}

TEST(WebServerTest, ListenAddressesAndTokensAreChecked) {
  WebServerOptions o;
  o.asset_dir = assetDir();
  o.listen = "0.0.0.0:0";
  try {
    WebServer s(o);
    FAIL() << "a non-local listen without a token was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--token"), std::string::npos) << e.what();
  }
  o.token = "short";
  EXPECT_THROW(checkSecurity(o), ConfigError);
  o.token = "has space in it";
  EXPECT_THROW(checkSecurity(o), ConfigError);
  o.token = "long-enough-token";
  EXPECT_NO_THROW(checkSecurity(o));
  EXPECT_TRUE(parseListen("127.0.0.1:8080").loopback);
  EXPECT_TRUE(parseListen("[::1]:0").loopback);
  EXPECT_TRUE(parseListen("localhost:80").loopback);
  EXPECT_EQ(parseListen("localhost:80").host, "127.0.0.1");
  EXPECT_FALSE(parseListen("192.168.1.5:80").loopback);
  // The listen rule every LaFlector server shares (common/listen_address.h): a bare port is loopback.
  EXPECT_EQ(parseListen("8080").host, "127.0.0.1");
  EXPECT_EQ(parseListen(":80").port, 80);
  EXPECT_TRUE(parseListen(":80").loopback);
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", "host:abc", "127.0.0.1:70000", "example.com:80", "::1:80", "[::1]"})
    EXPECT_THROW(parseListen(bad), ConfigError) << bad;
  // A port that is taken: a clear error.
  WebServerOptions a;
  a.listen = "127.0.0.1:0";
  a.asset_dir = o.asset_dir;
  WebServer first(a);
  a.listen = "127.0.0.1:" + std::to_string(first.port());
  EXPECT_THROW(WebServer second(a), InputError);
}

TEST(WebServerTest, ASlowClientLosesOldFramesAndDoesNotHoldUpTheOthers) {
  WebServerOptions o;
  o.listen = "127.0.0.1:0";
  o.asset_dir = assetDir();
  o.max_queued_frames = 4;
  WebServer server(o);
  const uint16_t port = server.port();
  // A client that does the handshake and then never reads.
  const int stuck = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(stuck, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string hello =
      "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
  ASSERT_EQ(::send(stuck, hello.data(), hello.size(), 0), static_cast<ssize_t>(hello.size()));
  WsClient fast(port, "/ws");
  for (int i = 0; i < 200 && server.stats().ws_clients < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(server.stats().ws_clients, 2);
  const std::string big(256 * 1024, 'x');
  for (int i = 1; i <= 200; ++i) server.broadcast("{\"seq\":" + std::to_string(i) + ",\"pad\":\"" + big + "\"}");
  // The fast client ends on the last frame, whatever it missed on the way.
  std::string last;
  while (auto m = fast.next(5)) {
    last = m->text.substr(0, 12);
    if (last == "{\"seq\":200,\"") break;
  }
  EXPECT_EQ(last, "{\"seq\":200,\"");
  EXPECT_GT(server.stats().ws_frames_dropped, 0);  // the stuck client's
  EXPECT_EQ(httpGet(port, "/").status, 200);
  ::close(stuck);
}

}  // namespace
}  // namespace laflector::web
