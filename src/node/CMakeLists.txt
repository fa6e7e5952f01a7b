laflector_add_library(node
  SOURCES node.cpp node_app.cpp lcm_listener.cpp
  DEPS laflector::calibration laflector::sensors_live laflector::sensors laflector::detection laflector::common)
