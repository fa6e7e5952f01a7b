laflector_add_test(background_model_test SOURCES background_model_test.cpp static_map_test.cpp evidence_grid_test.cpp
  DEPS laflector::mapping laflector::detection)
# Against MRPT's own grid: links libmrpt-maps (the apps do not).
laflector_add_test(log_odds_grid_test SOURCES log_odds_grid_test.cpp DEPS laflector::mapping mrpt::maps)
