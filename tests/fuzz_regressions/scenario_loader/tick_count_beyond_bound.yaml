schema_version: 1
name: ticks
time:
  dt_s: 0.0001
  duration_s: 36000
