# laflector-tracker --live with laflector-node processes over UDP multicast:
# loopback, a stopped and restarted node, and separate network namespaces.
laflector_add_test(live_tracker_test SOURCES live_tracker_test.cpp
  DEPS laflector::tracker_app laflector::node laflector::eval laflector::sim TIMEOUT 180)
add_dependencies(live_tracker_test laflector-tracker laflector-node)
