laflector_add_library(detect_app
  SOURCES detect_app.cpp
  DEPS laflector::detection laflector::sensors laflector::common CLI11::CLI11)
