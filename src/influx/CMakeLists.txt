# InfluxDB 1.x sink: line protocol POSTed over libcurl.
laflector_add_library(influx
  SOURCES http_client.cpp influx_sink.cpp
  DEPS laflector::analytics laflector::common Threads::Threads CURL::libcurl)
