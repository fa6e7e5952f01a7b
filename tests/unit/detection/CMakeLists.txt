laflector_add_test(detection_test SOURCES pipeline_test.cpp clustering_test.cpp lcm_detection_codec_test.cpp
  no_background_test.cpp trees_test.cpp
  DEPS laflector::detection)
laflector_add_test(cnn_detector_test SOURCES cnn_detector_test.cpp DEPS laflector::detection)
