#pragma once
/// @file Listen addresses of LaFlector's servers, and the one security rule:
/// a server listens on loopback (127.0.0.1) unless told otherwise, and a
/// non-loopback address is refused without an access token.

#include <string>

namespace laflector {

struct ListenAddress {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string text() const;  ///< "host:port" ("[::1]:port" for IPv6)
};

/// "HOST:PORT", "[V6]:PORT", ":PORT" or "PORT" (host 127.0.0.1); throws
/// ConfigError naming `what` and the text for anything else.
ListenAddress parseListenAddress(const std::string& text, const std::string& what);

/// 127.0.0.0/8, ::1 and "localhost".
bool isLoopbackHost(const std::string& host);

/// ConfigError naming `what` when a non-empty `token` is not 8 or more of
/// [A-Za-z0-9._~-] (characters a URL carries without escaping).
void checkAccessToken(const std::string& token, const std::string& what);

/// ConfigError when `address` is not loopback and `token` is empty, or when a
/// token is not 8 or more of [A-Za-z0-9._~-] (laflector-web's rule): a
/// dashboard reachable from the network needs a token; `what` names the flag.
void requireTokenOffLoopback(const ListenAddress& address, const std::string& token, const std::string& what);

}  // namespace laflector
