laflector_add_test(view_test SOURCES view_test.cpp
  DEPS laflector::view laflector::sim laflector::maptool opencv_videoio opencv_imgcodecs TIMEOUT 180)
add_dependencies(view_test laflector-view)
laflector_add_test(live_view_test SOURCES live_view_test.cpp
  DEPS laflector::view laflector::sensors laflector::lcm_types opencv_videoio opencv_imgcodecs TIMEOUT 120)
add_dependencies(live_view_test laflector-view laflector-sim laflector-tracker)
laflector_add_test(people_check_test SOURCES people_check_test.cpp DEPS laflector::view laflector::tracker_app TIMEOUT 300)
