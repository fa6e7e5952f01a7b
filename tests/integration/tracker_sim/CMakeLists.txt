laflector_add_test(tracker_sim_test SOURCES tracker_sim_test.cpp more_scenarios_test.cpp scenario_score.cpp
  DEPS laflector::tracker_app laflector::sim laflector::eval TIMEOUT 600)
laflector_add_test(standing_test SOURCES standing_test.cpp
  DEPS laflector::tracker_app laflector::sim laflector::maptool TIMEOUT 300)
