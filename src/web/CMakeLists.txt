# laflector-web: the live dashboard (Boost.Beast HTTP + WebSocket, header-only).
laflector_add_library(web
  SOURCES dashboard_state.cpp web_server.cpp assets.cpp web_app.cpp
  DEPS laflector::report laflector::analytics laflector::mapping laflector::site laflector::lcm_types
       Boost::headers Threads::Threads nlohmann_json::nlohmann_json)
