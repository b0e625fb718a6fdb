# Scale (issue 14): sixteen V's of eight UAVs (128 in all) cross a field of obstacles. Eight
# formations start on the west side and fly east (UAVs 1..64, lanes 200 m apart), eight start on
# the south side and fly north (65..128, lanes 150 m apart): every northbound path crosses every
# eastbound one. The northbound formations start further back the further east they are, so that
# each crosses the eastbound lanes just behind the eastbound formations. The obstacles sit just
# off the tracks of an eastbound and a northbound lane (or of a northbound one only): those
# formations split round them (8 splits). Each formation is its own group with its own goal
# (formations:, docs/scenario-reference.md). With the default agent-to-agent separation no pair
# comes closer than 16.6 m (safety.min_inter_agent_m 15), no UAV enters an R_p, and all 128 arrive
# by t = 147.5 s; with --set separation.enabled=false the closest pair is 14.5 m.
schema_version: 1
name: scale_16x8
description: "16 V's of 8 UAVs (128) cross a field of obstacles; the northbound paths cross the eastbound ones"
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
avoidance:
  recognition_range_m: 300
