# Scale (issue 14): 256 UAVs, the limit of a scenario. Two fields of scale_16x8 side by side:
# its sixteen V's of eight (UAVs 1..128) and the same sixteen 2,500 m further east (129..256),
# each field with its own obstacles; every northbound path crosses every eastbound one of its
# field. The fields are 900 m apart, beyond the 300 m recognition range and far beyond any
# separation conflict, so each field flies as scale_16x8 does, while every agent's separation
# check and the radar still see all 256. The reference simulator's speed at the limit is measured
# on this scenario (bench_guidance BM_ScaleScenario, docs/benchmarks.md).
schema_version: 1
name: scale_32x8
description: "two fields of scale_16x8 side by side: 32 V's of 8 UAVs (256)"
time:
  dt_s: 0.01
  duration_s: 170
formations:
  - count: 8
    spacing_m: 20
    leader_start_m: [0, -700, 0]
    heading_deg: 0
    goal_m: [1600, -700, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, -500, 0]
    heading_deg: 0
    goal_m: [1600, -500, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, -300, 0]
    heading_deg: 0
    goal_m: [1600, -300, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, -100, 0]
    heading_deg: 0
    goal_m: [1600, -100, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, 100, 0]
    heading_deg: 0
    goal_m: [1600, 100, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, 300, 0]
    heading_deg: 0
    goal_m: [1600, 300, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, 500, 0]
    heading_deg: 0
    goal_m: [1600, 500, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [0, 700, 0]
    heading_deg: 0
    goal_m: [1600, 700, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [150, -1050, 0]
    heading_deg: 90
    goal_m: [150, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [300, -1200, 0]
    heading_deg: 90
    goal_m: [300, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [450, -1350, 0]
    heading_deg: 90
    goal_m: [450, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [600, -1500, 0]
    heading_deg: 90
    goal_m: [600, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [750, -1650, 0]
    heading_deg: 90
    goal_m: [750, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [900, -1800, 0]
    heading_deg: 90
    goal_m: [900, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [1050, -1950, 0]
    heading_deg: 90
    goal_m: [1050, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [1200, -2100, 0]
    heading_deg: 90
    goal_m: [1200, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, -700, 0]
    heading_deg: 0
    goal_m: [4100, -700, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, -500, 0]
    heading_deg: 0
    goal_m: [4100, -500, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, -300, 0]
    heading_deg: 0
    goal_m: [4100, -300, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, -100, 0]
    heading_deg: 0
    goal_m: [4100, -100, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, 100, 0]
    heading_deg: 0
    goal_m: [4100, 100, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, 300, 0]
    heading_deg: 0
    goal_m: [4100, 300, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, 500, 0]
    heading_deg: 0
    goal_m: [4100, 500, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2500, 700, 0]
    heading_deg: 0
    goal_m: [4100, 700, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2650, -1050, 0]
    heading_deg: 90
    goal_m: [2650, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2800, -1200, 0]
    heading_deg: 90
    goal_m: [2800, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [2950, -1350, 0]
    heading_deg: 90
    goal_m: [2950, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [3100, -1500, 0]
    heading_deg: 90
    goal_m: [3100, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [3250, -1650, 0]
    heading_deg: 90
    goal_m: [3250, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [3400, -1800, 0]
    heading_deg: 90
    goal_m: [3400, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [3550, -1950, 0]
    heading_deg: 90
    goal_m: [3550, 900, 0]
  - count: 8
    spacing_m: 20
    leader_start_m: [3700, -2100, 0]
    heading_deg: 90
    goal_m: [3700, 900, 0]
obstacles:
  - position_m: [610, -490, 0]
    safety_radius_m: 40
  - position_m: [1060, -90, 0]
    safety_radius_m: 40
  - position_m: [610, 310, 0]
    safety_radius_m: 40
  - position_m: [1060, 710, 0]
    safety_radius_m: 40
  - position_m: [310, 820, 0]
    safety_radius_m: 40
  - position_m: [910, -1150, 0]
    safety_radius_m: 40
  - position_m: [3110, -490, 0]
    safety_radius_m: 40
  - position_m: [3560, -90, 0]
    safety_radius_m: 40
  - position_m: [3110, 310, 0]
    safety_radius_m: 40
  - position_m: [3560, 710, 0]
    safety_radius_m: 40
  - position_m: [2810, 820, 0]
    safety_radius_m: 40
  - position_m: [3410, -1150, 0]
    safety_radius_m: 40
avoidance:
  recognition_range_m: 300
