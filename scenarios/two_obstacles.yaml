# Several obstacles (GUIDANCE.md §10): the group acts on the conflicting obstacle with the
# smallest time to closest approach. Two obstacles 800 m apart give two avoidance episodes.
schema_version: 1
name: two_obstacles
description: "Five UAVs in a V; two obstacles on the way, avoided one after the other"
time:
  dt_s: 0.01
  duration_s: 200
formation:
  shape: v
  count: 5
goal:
  position_m: [3000, 0, 0]
obstacles:
  - position_m: [800, 60, 0]
    safety_radius_m: 40
  - position_m: [1700, -70, 0]
    safety_radius_m: 40
