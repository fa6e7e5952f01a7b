# Training data and held-out figures of the learned detectors (the labelled
# recordings, the fixed split, simulated scenes).
laflector_add_library(cnn_data
  SOURCES labelled_data.cpp training_export.cpp
  DEPS laflector::detection laflector::sim laflector::eval laflector::sensors laflector::common opencv_core)
