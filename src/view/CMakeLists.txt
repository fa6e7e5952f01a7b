# laflector-view: frames of a recording or of live LCM traffic over the site
# (video, PNG, window).
laflector_add_library(view
  SOURCES view.cpp run_view.cpp live_view.cpp view_output.cpp view_cli.cpp people_check.cpp
  DEPS laflector::plot laflector::analytics laflector::tracker_app laflector::sensors laflector::sensors_live laflector::detection
       laflector::report laflector::lcm_types CLI11::CLI11 opencv_imgcodecs opencv_videoio opencv_highgui)
