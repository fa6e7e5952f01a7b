laflector_add_library(training
  SOURCES training_data.cpp train_app.cpp train_cnn.cpp
  DEPS laflector::cnn_data laflector::detection laflector::eval laflector::sim laflector::mapping laflector::sensors laflector::common
       CLI11::CLI11)
