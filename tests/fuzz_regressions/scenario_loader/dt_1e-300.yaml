# issue 15: main overflowed the tick count, flew 1 tick and exited 0
schema_version: 1
name: dt_1e-300
time:
  dt_s: 1e-300
