laflector_add_test(background_model_test SOURCES background_model_test.cpp static_map_test.cpp evidence_grid_test.cpp
  DEPS laflector::mapping laflector::detection)
