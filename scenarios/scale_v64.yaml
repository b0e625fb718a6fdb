# Scale (issue 14): one V of 64 UAVs (leader 1, left branch 2, 4, …, 64; right branch 3, 5, …,
# 63) at 20 m spacing, 450 m wide at the back, past one obstacle just left of the leader's track. The
# rigid-turn limit of so wide a V is tiny, so the V splits round the obstacle, which passes
# between its two branches; they fly on to their goals.
schema_version: 1
name: scale_v64
description: "One V of 64 UAVs past an obstacle: the V splits into its branches"
time:
  dt_s: 0.01
  duration_s: 120
formation:
  shape: v
  count: 64
  spacing_m: 20
goal:
  position_m: [1600, 0, 0]
obstacles:
  - position_m: [700, 15, 0]
    safety_radius_m: 40
avoidance:
  recognition_range_m: 450
