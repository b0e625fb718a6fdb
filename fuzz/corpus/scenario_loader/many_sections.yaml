schema_version: 1
name: many_sections
description: every section once
time: {dt_s: 0.02, duration_s: 30, stop_when_arrived: false}
vehicle: {v_cruise_mps: 20, v_min_mps: 15, v_max_mps: 25}
formations:
  - {shape: v, count: 3, goal_m: [600, 0, 0]}
  - {shape: custom, count: 2, leader_start_m: [0, 200, 0], goal_m: [600, 200, 0]}
agents:
  - {id: 4, slot_m: [0, 0, 0]}
  - {id: 5, slot_m: [-30, 20, 0], vehicle: {v_max_mps: 24}}
goal: {arrival_radius_m: 40}
obstacles:
  - {position_m: [300, 10, 0], velocity_mps: [0, 1, 0], safety_radius_m: 25}
avoidance: {vertical_enabled: true, altitude_floor_m: -100, exit_rule: zeta_only}
formation_keeping: {k_f_per_s: 0.3}
radar: {range_noise_sigma_m: 1, dropout_probability: 0.1, seed: 7}
safety: {min_inter_agent_m: 10}
separation: {enabled: true, radius_m: 12}
faults: {lease_s: 0.5, plan: ["kill:2@5s", "stop:3@4s+1s", "restart:2@8s", "kill:radar@6s"]}
network:
  seed: 3
  loss: 0.1
  agent_state: {delay_s: 0.02, jitter: normal, jitter_s: 0.01}
  pairs:
    - {from: radar, to: 2, stream: radar_track, loss: 0.5}
    - {from: 1, to: 3, range_d0_m: 100, range_dmax_m: 400}
