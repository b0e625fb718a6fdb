# issue 15: main blamed the duplicate on the --set and dropped the file line
schema_version: 1
name: dup
time:
  dt_s: 0.01
  dt_s: 0.02
#%set
time.dt_s=0.05
