# laflector-site: which processes run a site (site_plan), keeping them up (supervisor), the CLI (site_app).
laflector_add_library(site_runner
  SOURCES site_plan.cpp supervisor.cpp site_app.cpp
  DEPS laflector::site laflector::sensors laflector::common nlohmann_json::nlohmann_json CLI11::CLI11)
