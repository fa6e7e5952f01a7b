# laflector-tracker options for the simulator's scenes: the defaults, with
# the clutter rule off (the simulator has no clutter the background cannot
# learn, and its people often stand where they start).
lifecycle:
  confirm_min_travel_m: 0.0
# The close-pass rule (on by default) is off here: on the real-trajectory
# scenes it costs the seq_hotel standing stretch IDF1 0.959 -> 0.932; on
# crowd it gains IDF1 0.65-0.77 -> 0.78-0.86 (docs/tracking.md, Hidden people).
# The merged-blob model (association.merge_distance_m) replaces it here:
# crowd seed 1 (tuning) IDF1 mean 0.827 -> 0.850, seeds 0 / 7 (validation)
# 0.849 -> 0.850 / 0.791 -> 0.808; zara01 0.908 -> 0.933 (docs/tracking.md).
association:
  pass_distance_m: 0.0
  merge_distance_m: 0.6
# Offline: a track is published from its first detection and not past its
# last one when it ended unseen (off by default: on the real recordings the
# back-filled births cost populated_2's view check 0.170 -> 0.174 of people
# without a return; on the trajectories MOTA 0.944/0.923/0.950 -> 0.984/0.983/0.990).
smoothing:
  drop_unseen_tail: true
  fill_births: true
# Swap repair: an encounter in which one track ended is judged with a track
# born within 1 s after it as that track's after piece (off by default; crowd
# seed 1 (tuning) IDF1 mean 0.854 -> 0.867, seeds 0 / 7 (validation) 0.852 ->
# 0.861 / 0.810 -> 0.813, seq_eth 0.890 -> 0.896; docs/tracking.md).
  swap_birth_window_s: 1.0
