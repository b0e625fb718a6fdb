# Vertical-plane avoidance (GUIDANCE.md §8.1): a spherical obstacle 25 m below the formation's
# altitude, dead ahead. Climbing over it needs a smaller deflection (≈ 0.06 rad) than turning
# round it (≈ 0.25 rad), so the formation pulls up as one group (a common climb needs no speed
# change), passes over and returns to the goal altitude.
schema_version: 1
name: sphere_3d
description: "Five UAVs at 100 m; a sphere centred 25 m below their path: avoided in the vertical plane"
time:
  dt_s: 0.01
  duration_s: 180
formation:
  shape: v
  count: 5
  leader_start_m: [0, 0, 100]
goal:
  position_m: [3000, 0, 100]
obstacles:
  - position_m: [800, 0, 75]
    safety_radius_m: 40
avoidance:
  vertical_enabled: true
  altitude_floor_m: 0
