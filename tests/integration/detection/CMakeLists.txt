laflector_add_test(detection_sim_test SOURCES detection_sim_test.cpp
  DEPS laflector::detection laflector::mapping laflector::sim TIMEOUT 240)
laflector_add_test(detection_real_test SOURCES detection_real_test.cpp
  DEPS laflector::detection laflector::sensors TIMEOUT 240)
laflector_add_test(extraction_digest_test SOURCES extraction_digest_test.cpp
  DEPS laflector::detection laflector::sensors laflector::sim TIMEOUT 240)
