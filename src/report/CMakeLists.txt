# laflector-report's job (charts, HTML page, files), the live ZONE_COUNTS publisher and MQTT out.
laflector_add_library(report
  SOURCES charts.cpp report.cpp live.cpp mqtt_out.cpp report_app.cpp
  DEPS laflector::analytics laflector::influx laflector::mqtt laflector::plot laflector::lcm_types opencv_imgcodecs
       nlohmann_json::nlohmann_json)
