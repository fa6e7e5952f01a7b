laflector_add_test(platform_test SOURCES pose_provider_test.cpp scan_matcher_test.cpp map_localizer_test.cpp
  DEPS laflector::platform laflector::detection laflector::mapping)
