# A moving obstacle (β = 0.5): an intruder crossing the formation's path from the left at
# 10 m/s, timed to be on the path when the formation arrives. The DG law's (1 + β) factor and
# the moving-obstacle relative velocity are exercised; every UAV must stay ≥ R_p.
schema_version: 1
name: moving_obstacle
description: "Five UAVs in a V; an obstacle crosses their path at 10 m/s (beta = 0.5)"
time:
  dt_s: 0.01
  duration_s: 180
formation:
  shape: v
  count: 5
goal:
  position_m: [3000, 0, 0]
obstacles:
  - position_m: [1000, 500, 0]
    velocity_mps: [0, -10, 0]
    safety_radius_m: 40
avoidance:
  recognition_range_m: 450
