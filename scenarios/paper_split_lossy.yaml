# Paper scenario B (paper_split.yaml) over an impaired network: every message between processes
# is 50 ms late plus a uniform jitter of up to 20 ms, and 10 % of the samples are lost (seed 3).
# Each agent acts on what it received (docs/network.md); its own state is never delayed.
# `skein sim` and `skein run --mode lockstep` fly it bit for bit alike.
schema_version: 1
name: paper_split_lossy
description: "Paper scenario B over a lossy link: 50 ms delay, 20 ms jitter, 10 % loss, seed 3"
time:
  dt_s: 0.01
  duration_s: 180
  stop_when_arrived: true
vehicle:
  v_cruise_mps: 20
  v_min_mps: 15
  v_max_mps: 25
  tau_v_s: 1.0
  a_x_max_mps2: 3
  tau_psi_s: 0.5
  omega_max_radps: 0.35
formation:
  shape: v
  count: 5
  half_angle_deg: 45
  spacing_m: 30
  leader_start_m: [0, 0, 0]
  heading_deg: 0
goal:
  position_m: [3000, 0, 0]
  arrival_radius_m: 50
  gain_k_g_per_s: 0.5
obstacles:
  - position_m: [800, 10, 0]
    velocity_mps: [0, 0, 0]
    safety_radius_m: 40
avoidance:
  guidance_margin: 0.10
  recognition_range_m: 300
  exit_margin: 1.05
  gain_k_per_s: 0.3
  boundary_layer_rad: 0.10
  d0_margin: 0.05
  split_enabled: true
  dwell_s: 1.0
formation_keeping:
  k_f_per_s: 0.4
  dv_max_mps: 5
  k_h_per_s: 1.5
network:
  seed: 3
  delay_s: 0.05
  jitter_s: 0.02
  loss: 0.1
