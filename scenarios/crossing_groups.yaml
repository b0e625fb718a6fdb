# Agent-to-agent separation (docs/architecture.md, "Agent-to-agent separation"): two groups whose
# paths cross. The V flies east, turns north to its goal and splits round the obstacle into
# {1,2,4} (left) and {3,5} (right). The goals are the slots in the heading-0 frame, so once past
# the obstacle group {3,5} must cross group {1,2,4}'s track to reach goals on its west side.
# Without separation (--set separation.enabled=false) UAV 2 and UAV 3 come within 3.0 m; with the
# default separation (R_sep 15 m) no pair of agents comes closer than 16.4 m.
schema_version: 1
name: crossing_groups
description: "Split round an obstacle, then the two groups cross: agent-to-agent separation"
time:
  dt_s: 0.01
  duration_s: 240
formation:
  shape: v
  count: 5
  heading_deg: 0
goal:
  position_m: [0, 3000, 0]
obstacles:
  - position_m: [150, 1200, 0]
    safety_radius_m: 40
