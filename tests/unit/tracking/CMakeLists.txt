laflector_add_test(tracking_test
  SOURCES hungarian_test.cpp track_filter_test.cpp tracker_test.cpp tracker_options_test.cpp fixed_lag_smoother_test.cpp identity_repair_test.cpp
  DEPS laflector::tracking)
