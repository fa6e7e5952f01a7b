#include "common/listen_address.h"

#include <arpa/inet.h>

#include <cctype>

#include "common/error.h"

namespace laflector {

std::string ListenAddress::text() const {
  const std::string h = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  return h + ":" + std::to_string(port);
}

ListenAddress parseListenAddress(const std::string& text, const std::string& what) {
  ListenAddress a;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find("]:");
    if (close == std::string::npos) throw ConfigError(what + " '" + text + "': expected [IPv6]:PORT");
    a.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    if (text.find(':') != colon) throw ConfigError(what + " '" + text + "': write an IPv6 address as [ADDR]:PORT");
    if (colon > 0) a.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  try {
    std::size_t used = 0;
    a.port = std::stoi(port, &used);
    if (used != port.size()) throw ConfigError("");
  } catch (const std::exception&) {
    throw ConfigError(what + " '" + text + "': expected HOST:PORT with a numeric port");
  }
  if (a.port < 0 || a.port > 65535) throw ConfigError(what + " '" + text + "': port out of range");
  if (a.host.empty()) throw ConfigError(what + " '" + text + "': empty host");
  return a;
}

bool isLoopbackHost(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  return false;
}

void requireTokenOffLoopback(const ListenAddress& a, const std::string& token, const std::string& what) {
  if (isLoopbackHost(a.host)) return;
  if (token.empty())
    throw ConfigError(what + " " + a.text() +
                      " is reachable from the network: give an access token (8 or more of [A-Za-z0-9._~-]), "
                      "or listen on 127.0.0.1");
  checkAccessToken(token, what);
}

void checkAccessToken(const std::string& token, const std::string& what) {
  if (token.empty()) return;
  if (token.size() < 8) throw ConfigError(what + ": the access token must have 8 characters or more");
  for (unsigned char c : token)
    if (!std::isalnum(c) && c != '.' && c != '_' && c != '~' && c != '-')
      throw ConfigError(what + ": the access token may hold only letters, digits and . _ ~ -");
}

}  // namespace laflector
