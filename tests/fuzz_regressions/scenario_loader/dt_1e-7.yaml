# issue 15: main flew it into std::bad_alloc (1.8e9 ticks reserved)
schema_version: 1
name: tiny_dt
time:
  dt_s: 1e-7
