# laflector-tracker options for the simulator's scenes: the defaults, with
# the clutter rule off (the simulator has no clutter the background cannot
# learn, and its people often stand where they start).
lifecycle:
  confirm_min_travel_m: 0.0
# The close-pass rule (on by default) is off here: on the real-trajectory
# scenes it costs the seq_hotel standing stretch IDF1 0.959 -> 0.932; on
# crowd it gains IDF1 0.65-0.77 -> 0.78-0.86 (docs/tracking.md, Hidden people).
association:
  pass_distance_m: 0.0
