# issue 15: main accepted it as finite; gnuplot then failed and the run folder was lost
schema_version: 1
name: far
obstacles:
  - position_m: [1e300, 0, 0]
