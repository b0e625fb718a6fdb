# Nine UAVs in a V (left branch 2, 4, 6, 8; right branch 3, 5, 7, 9). The outer vehicles sit
# 120 m from the leader, so the rigid-turn limit is tight (ω_lim ≈ 0.054 rad/s) and an obstacle
# near the leader's track splits the V.
schema_version: 1
name: v9
description: "Nine UAVs in a V; obstacle at (900, 15): the left branch splits off under UAV 2"
time:
  dt_s: 0.01
  duration_s: 200
formation:
  shape: v
  count: 9
goal:
  position_m: [3000, 0, 0]
obstacles:
  - position_m: [900, 15, 0]
    safety_radius_m: 40
avoidance:
  recognition_range_m: 450
