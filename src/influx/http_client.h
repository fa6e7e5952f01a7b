#pragma once
/// @file A small blocking HTTP client over libcurl (Debian libcurl4-openssl-dev):
/// one request per call, a timeout on connect and on the whole request.
/// Enough for InfluxDB's /write, /query and /ping.

#include <string>

namespace laflector::influx {

struct HttpResponse {
  int status = 0;     ///< HTTP status; 0 when no reply (see error)
  std::string body;
  std::string error;  ///< why there is no reply (connect refused, timeout, ...)
  bool ok() const { return status >= 200 && status < 300; }
};

/// Sends `method path` with `body` to host:port. Never throws; a network
/// failure is status 0 with `error` set.
HttpResponse httpRequest(const std::string& host, int port, const std::string& method, const std::string& path,
                         const std::string& body = "", int timeout_ms = 2000,
                         const std::string& content_type = "text/plain; charset=utf-8");

/// Percent-encodes a query-string value (RFC 3986 unreserved kept; curl_easy_escape).
std::string urlEncode(const std::string& s);

}  // namespace laflector::influx
