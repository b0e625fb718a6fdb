schema_version: 1
name: with_sets
time: {dt_s: 0.05, duration_s: 10}
obstacles:
  - {position_m: [300, 0, 0], safety_radius_m: 30}
#%set
obstacles.1.position_m=[500, 20, 0]
avoidance.recognition_range_m=150
time.dt_s=0.02
