# laflector-tracker's logic: the pipeline (no I/O), offline and live runners,
# outputs (CSV, TRACKS LCM log, PNG).
laflector_add_library(tracker_app
  SOURCES tracker_pipeline.cpp bump_guard.cpp recalibrated_site.cpp track_output.cpp offline.cpp offline_file.cpp live.cpp
  DEPS laflector::calibration laflector::calibration_job laflector::fusion laflector::tracking laflector::detection laflector::mapping laflector::sensors
       laflector::site laflector::common laflector::lcm_types opencv_core opencv_imgproc opencv_imgcodecs)
