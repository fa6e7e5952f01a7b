# Bumped-sensor check of laflector-tracker and laflector-node (--bump-options):
# every value here is the built-in default (calibration::BumpWatchOptions).
# Each sensor's scans are compared with its reference background
# (background_<sensor>.yaml beside the site's map, written by laflector-calibrate).
match_tolerance_m: 0.15        # a return within this of the reference surface matches it [m]
threshold: 0.15                # mismatch fraction (returns behind the surface or missing) that is suspect
min_beams: 200                 # fewer compared beams in the window: no verdict (mismatch -1)
window_s: 2.0                  # the mismatch is over the scans of the last window [s]
hold_s: 3.0                    # BUMPED after this long above the threshold; OK again after this long below [s]
exclude_bumped: true           # leave a suspect or bumped sensor's detections out of tracking
auto_recalibrate: false        # re-estimate a bumped sensor's pose in place (--auto-recalibrate)
recalibrate_collect_s: 5.0     # seconds of its scans after the verdict used for that [s]
recalibrate_max_residual_m: 0.05  # accept the new pose only with at most this static residual RMS [m]
recalibrate_min_overlap: 0.2   # ... and at least this fraction of its points on another sensor's surface
