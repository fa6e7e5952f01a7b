# laflector-tracker's logic: the pipeline (no I/O), offline and live runners,
# outputs (CSV, TRACKS LCM log, PNG), the app's flags.
laflector_add_library(tracker_app
  SOURCES tracker_pipeline.cpp scan_history.cpp bump_guard.cpp recalibrated_site.cpp track_output.cpp offline.cpp offline_file.cpp offline_batch.cpp prefetch_source.cpp live.cpp
          tracker_cli.cpp
  DEPS laflector::calibration laflector::calibration_job laflector::fusion laflector::tracking laflector::detection laflector::mapping laflector::platform laflector::sensors
       laflector::site laflector::common laflector::lcm_types CLI11::CLI11 opencv_core opencv_imgproc)
