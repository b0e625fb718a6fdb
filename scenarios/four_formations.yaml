# Four V's of six UAVs (24 in all), each its own group with its own goal (formations:,
# docs/scenario-reference.md), on parallel lanes 200 m apart: three fly east, one (UAVs 19..24)
# flies west against them on the outside lane. The first formation splits round an obstacle.
# Small enough for a lockstep process test (process.lockstep_formations) that checks a
# distributed run of several formations against skein sim. scale_16x8 has formations whose paths
# cross (128 agents).
schema_version: 1
name: four_formations
description: "Four V's of 6 UAVs (24) on parallel lanes, one splitting round an obstacle"
time:
  dt_s: 0.02
  duration_s: 60
formations:
  - count: 6
    spacing_m: 20
    leader_start_m: [0, -100, 0]
    heading_deg: 0
    goal_m: [1000, -100, 0]
  - count: 6
    spacing_m: 20
    leader_start_m: [0, 100, 0]
    heading_deg: 0
    goal_m: [1000, 100, 0]
  - count: 6
    spacing_m: 20
    leader_start_m: [0, 300, 0]
    heading_deg: 0
    goal_m: [1000, 300, 0]
  - count: 6
    spacing_m: 20
    leader_start_m: [1000, 500, 0]
    heading_deg: 180
    goal_m: [0, 500, 0]
obstacles:
  - position_m: [460, -90, 0]
    safety_radius_m: 40
avoidance:
  recognition_range_m: 300
