# Tuned options of laflector-tracker (every key optional; defaults in
# src/tracking/tracker_options.h). Unknown keys are errors.
motion:
  model: kalman              # kalman | particle
  accel_psd_m2ps3: 1.0       # white-acceleration noise q [m^2/s^3]
  init_speed_sigma_mps: 1.0
  max_speed_mps: 3.0
  min_measurement_sigma_m: 0.03
  coast_velocity_tau_s: 4.0
particle:
  particles: 300
  resample_ess: 0.5
  seed: 1
association:
  gate_chi2: 13.8            # 99.9 % of chi^2 with 2 dof
  gate_max_distance_m: 1.2
  gate_growth_mps: 1.0
  min_likelihood: 0.0
  pass_distance_m: 0.6            # two tracks this close, moving apart: a detection near both fuses into neither (0 = off)
  pass_min_relative_speed_mps: 0.5
lifecycle:
  confirm_hits: 4
  confirm_min_age_s: 0.25
  tentative_timeout_s: 1.0
  confirm_min_travel_m: 0.3
  tentative_max_unseen_s: 0.35
  coast_after_s: 0.3
  max_unseen_visible_s: 0.8
  max_unseen_occluded_s: 4.0
  max_shown_occluded_s: 3.0       # hidden tracks are published (state occluded) this long
  max_hold_stationary_s: 120.0
  hold_min_travel_m: 0.3
  stationary_speed_mps: 0.25
  hold_sigma_m: 0.1
  max_position_sigma_m: 6.0
  duplicate_distance_m: 0.3
  duplicate_speed_diff_mps: 0.6
  duplicate_time_s: 0.3
  birth_exclusion_m: 0.35
  beside_distance_m: 0.5          # a weak detection this close to a confirmed track is its (0 = off)
  beside_confirm_likelihood: 0.65 # weak: below this (a lone leg scores <= 0.6)
  beside_attached: true           # and a weak one right beside a nearer cluster of its scan (no free space between) that is beside one
  weak_clutter_ignored: true      # a lone leg on static clutter starts, feeds and keeps standing no track (with the clutter rule)
  static_support_hits: 6          # detections in a row on static structure (evidence grid): deleted (0 = off)
  unseen_free_needs_motion: true  # born where space was never seen free: must move to be confirmed
  recall_window_s: -1             # identity of a track deleted unseen, taken back in its gate this long after (-1: 4 s = max_unseen_occluded_s on a moving platform, off on a static site; 0 = off)
smoothing:
  lag_s: 3.0                      # offline output: fixed-lag smoother (laflector-tracker --no-smooth: online)
  drop_unresolved_hidden: true    # offline: no occluded rows for a track that ended before it was seen again
  swap_repair: true               # offline: two tracks that exchanged people in a close encounter get them back (motion before/after)
  swap_distance_m: 0.8            # an encounter: two tracks closer than this
  swap_max_encounter_s: 4.0       # longer together is walking together: not judged
  swap_window_s: 1.0              # motion fitted over this long before and after
  swap_accel_psd_m2ps3: 0.15      # how much a course may change over the encounter (CV white acceleration)
  swap_min_evidence: 10.0         # exchange when keeping costs this much more (2 x log-likelihood ratio)
