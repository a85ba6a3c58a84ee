# Motion and simulation parameters used to compute grasp poses and to run the kinematic world.
grasp:
  approach_m: 0.10        # pre-grasp stand-off above the grasp point
  lift_m: 0.12            # how far the object is lifted after closing
  finger_depth_m: 0.03    # how far below the object's top the fingertips close (at most half its height)
  place_clearance_m: 0.005  # gap left under a placed object
  handover_standoff_m: 0.25 # the hand stops this far short of the user point
  handover_max_reach_m: 0.65 # ... and never further than this from the shoulder
  # grasp candidates, tried in this order: top (fingers along the box axes), top_rotated (45 deg between
  # them), side (hand level, coming from the shoulder's side); the first whose poses all solve is used
  families: [top, top_rotated, side]

ik:
  tolerance: 1.0e-6       # pose error norm (log6) that counts as solved
  max_iterations: 30      # per descent; a descent that stops improving is cut short anyway
  restarts: 30            # restarts (spread over the joint box) after the seeded attempt
  time_budget_ms: 0       # per pose; 0 = bounded by the restart count only, so runs are reproducible
  seed: 7                 # RNG seed of the restarts, so runs are deterministic
  # remembered solutions for nearby targets (see --ik-memory): after_seed = tried when the seed fails
  # (runs stay reproducible), first = tried before the seed (faster, bench/ik_warm_start.py), or off
  warm_start: after_seed

collision:
  check: true             # check every planned joint path against the scene boxes (coal)
  path_resolution_rad: 0.05  # largest joint step between two checked configurations on a path

execution:
  tick_s: 0.1             # simulated seconds per tick
  max_ticks: 3000         # a run that has not ended by then is halted and the fail-safe runs
  gripper_speed_mps: 0.1  # finger opening speed
  watchdog_s: 0.5         # wall-clock bound on one tick's work; a tick that takes longer halts the run
