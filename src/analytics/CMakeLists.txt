# Figures from trajectories (no OpenCV, no LCM): occupancy, zones, lines,
# heatmap, proximity; CSV/JSON Lines exports.
laflector_add_library(analytics
  SOURCES tracks.cpp analytics.cpp export.cpp live_counter.cpp live_dwell.cpp
  DEPS laflector::common laflector::geometry laflector::site Eigen3::Eigen nlohmann_json::nlohmann_json)
