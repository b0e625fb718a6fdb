#!/usr/bin/env bash
# End-to-end checks of the `skein` command line: exit codes, error messages naming the file,
# line and key, nothing written on bad input, compare of two runs. Usage: cli_test.sh SKEIN SCENARIOS
set -u
skein=$1
scenarios=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() {  # check NAME EXPECTED_RC ACTUAL_RC
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit code $3, expected $2"; fail=1; else echo "ok   $1"; fi
}

"$skein" --help > "$work/help.txt" 2>&1; check "help" 0 $?
grep -q "sim" "$work/help.txt" || { echo "FAIL help lists no sim"; fail=1; }

# A malformed scenario: an unknown key on line 6 → exit 2, message with file:line: key, no folder.
printf 'schema_version: 1\nname: bad\nformation:\n  count: 5\navoidance:\n  gain_k_per_sec: 0.3\n' > "$work/bad.yaml"
"$skein" sim "$work/bad.yaml" --out "$work/out_bad" > "$work/bad.txt" 2>&1; check "unknown key" 2 $?
grep -q "bad.yaml:6: avoidance.gain_k_per_sec" "$work/bad.txt" || { echo "FAIL message: $(cat "$work/bad.txt")"; fail=1; }
[ ! -e "$work/out_bad" ] || { echo "FAIL a folder was written for a bad scenario"; fail=1; }
ls "$work" | grep -q partial && { echo "FAIL a partial folder was left"; fail=1; }

# A NaN where a number belongs.
printf 'schema_version: 1\nname: nan\ngoal:\n  position_m: [.nan, 0, 0]\n' > "$work/nan.yaml"
"$skein" sim "$work/nan.yaml" --out "$work/out_nan" > "$work/nan.txt" 2>&1; check "NaN value" 2 $?
grep -q "nan.yaml:4" "$work/nan.txt" || { echo "FAIL NaN message: $(cat "$work/nan.txt")"; fail=1; }

# Bounds (docs/scenario-reference.md): a step of 1e-7 s (once std::bad_alloc, exit 1) and an
# obstacle at x = 1e300 (once a gnuplot failure that lost the CSVs) → exit 2, the bound and the
# value named, nothing written.
"$skein" sim "$scenarios/paper_split.yaml" --set time.dt_s=1e-7 --out "$work/out_dt" > "$work/dt.txt" 2>&1
check "step below its bound" 2 $?
grep -q -- "paper_split.yaml: --set time.dt_s=1e-7: time.dt_s: value 1e-07 is out of range: must be \[1e-04, 0.1\] s" "$work/dt.txt" \
  || { echo "FAIL dt message: $(cat "$work/dt.txt")"; fail=1; }
[ ! -e "$work/out_dt" ] || { echo "FAIL a folder was written for a step below its bound"; fail=1; }
printf 'schema_version: 1\nname: far\nobstacles:\n  - safety_radius_m: 40\n    position_m: [1e300, 0, 0]\n' > "$work/far.yaml"
"$skein" sim "$work/far.yaml" --out "$work/out_far" > "$work/far.txt" 2>&1; check "coordinate beyond its bound" 2 $?
grep -q "far.yaml:5: obstacles\[0\].position_m\[0\]: value 1e+300 is out of range: must be in \[-1e+06, 1e+06\] m" "$work/far.txt" \
  || { echo "FAIL far message: $(cat "$work/far.txt")"; fail=1; }
[ ! -e "$work/out_far" ] || { echo "FAIL a folder was written for a coordinate beyond its bound"; fail=1; }

# A missing file and a bad override.
"$skein" sim "$work/none.yaml" --out "$work/o1" > /dev/null 2>&1; check "missing file" 2 $?
"$skein" sim "$scenarios/paper_split.yaml" --set avoidance.gain_k_per_s=abc --out "$work/o2" > "$work/set.txt" 2>&1
check "bad override" 2 $?
grep -q -- "--set avoidance.gain_k_per_s=abc" "$work/set.txt" || { echo "FAIL override message: $(cat "$work/set.txt")"; fail=1; }

# A good flight → exit 0 and a complete folder; an existing folder is refused.
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/run_a" --no-plots --quiet; check "paper_split" 0 $?
for f in scenario.yaml states.csv separations.csv events.csv summary.json; do
  [ -s "$work/run_a/$f" ] || { echo "FAIL run folder lacks $f"; fail=1; }
done
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/run_a" --no-plots --quiet 2> /dev/null
check "existing folder refused" 2 $?

# Splitting off in B-strict → a violation → exit 3, and the violation is in events.csv.
"$skein" sim "$scenarios/split_needed.yaml" --set avoidance.split_enabled=false --out "$work/run_v" --no-plots --quiet 2> /dev/null
check "violation exit code" 3 $?
grep -q ",violation," "$work/run_v/events.csv" || { echo "FAIL no violation event"; fail=1; }

# compare: identical runs → 0; different runs → 4.
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/run_b" --no-plots --quiet
"$skein" compare "$work/run_a" "$work/run_b" > "$work/cmp.txt"; check "compare identical" 0 $?
"$skein" compare "$work/run_a" "$work/run_v" > /dev/null; check "compare different" 4 $?

# Output folders (one rule for every command): missing parents are created; --force replaces a
# folder Skein wrote, never one with someone else's files in it, nor one that holds the input.
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/new/deeper/run" --no-plots --quiet
check "missing parents created" 0 $?
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/run_a" --no-plots --quiet --force
check "--force replaces Skein's folder" 0 $?
mkdir -p "$work/notes/sub"; echo mine > "$work/notes/notes.txt"
"$skein" sim "$scenarios/paper_split.yaml" --out "$work/notes" --no-plots --quiet --force > "$work/f.txt" 2>&1
check "--force refuses a foreign folder" 2 $?
grep -q "notes" "$work/f.txt" || { echo "FAIL force message: $(cat "$work/f.txt")"; fail=1; }
[ -f "$work/notes/notes.txt" ] && [ -d "$work/notes/sub" ] || { echo "FAIL --force destroyed a foreign folder"; fail=1; }
mkdir -p "$work/proj/scenarios"; cp "$scenarios/paper_split.yaml" "$work/proj/scenarios/"
"$skein" sim "$work/proj/scenarios/paper_split.yaml" --out "$work/proj/scenarios" --force --no-plots --quiet > "$work/i.txt" 2>&1
check "--out holding the input refused" 2 $?
[ -f "$work/proj/scenarios/paper_split.yaml" ] || { echo "FAIL the input scenario was removed"; fail=1; }
"$skein" montecarlo --runs 2 --scenario "$scenarios/paper_preserved.yaml" --out "$work/notes" --force > "$work/m.txt" 2>&1
check "montecarlo --force refuses a foreign folder" 2 $?
grep -q "notes" "$work/m.txt" || { echo "FAIL montecarlo message: $(cat "$work/m.txt")"; fail=1; }
"$skein" montecarlo --runs 2 --scenario "$scenarios/paper_preserved.yaml" --out "$work/mc/a" > /dev/null 2>&1
check "montecarlo into new parents" 0 $?
"$skein" montecarlo --runs 2 --scenario "$scenarios/paper_preserved.yaml" --out "$work/mc/a" --force > /dev/null 2>&1
check "montecarlo --force on its own folder" 0 $?
"$skein" swarm-bench --out "$work/notes/notes.txt" > "$work/b.txt" 2>&1
check "swarm-bench refuses an existing report before measuring" 2 $?

# --discovery (docs/network.md#discovery): bad values and what cannot work are refused, exit 2,
# naming the problem, before any process starts. Domain 59 (the discovery tests' own); the only
# participant made is the launcher's probe, a client that talks to nobody but 127.0.0.1:7404.
expect_refused() {  # expect_refused NAME PATTERN COMMAND...
  local name=$1 pattern=$2; shift 2
  "$@" > "$work/d.txt" 2>&1; check "$name" 2 $?
  grep -q -- "$pattern" "$work/d.txt" || { echo "FAIL $name message: $(cat "$work/d.txt")"; fail=1; }
}
s=$scenarios/paper_split.yaml
expect_refused "--discovery bogus" "multicast is not one of simple, server, server=IP:PORT" \
  "$skein" run "$s" --discovery multicast --loopback --domain 59 --out "$work/d1"
expect_refused "--discovery server=host" "'localhost' is not an IPv4 address" \
  "$skein" run "$s" --discovery server=localhost:11811 --loopback --domain 59 --out "$work/d2"
expect_refused "--discovery server=ip without port" "no port" \
  "$skein" agent --id 1 --scenario "$s" --discovery server=127.0.0.1 --loopback --domain 59
expect_refused "SKEIN_DISCOVERY bad" "port '0' is not in 1..65535" \
  env SKEIN_DISCOVERY=server=127.0.0.1:0 "$skein" radar --scenario "$s" --loopback --domain 59
expect_refused "a role with plain server" "needs the server's address, server=IP:PORT" \
  "$skein" agent --id 1 --scenario "$s" --discovery server --loopback --domain 59
expect_refused "server=ADDR with --hosts" "bridge reaches nothing outside" \
  "$skein" run "$s" --discovery server=10.0.0.1:11811 --hosts per-process --domain 59 --out "$work/d3"
expect_refused "ROS_DISCOVERY_SERVER set" "ROS_DISCOVERY_SERVER=127.0.0.1:11811 would make" \
  env ROS_DISCOVERY_SERVER=127.0.0.1:11811 "$skein" agent --id 1 --scenario "$s" --loopback --domain 59
expect_refused "skein run with ROS_DISCOVERY_SERVER set" "ROS_DISCOVERY_SERVER=127.0.0.1:11811 would make" \
  env ROS_DISCOVERY_SERVER=127.0.0.1:11811 "$skein" run "$s" --loopback --domain 59 --out "$work/d5"
grep -q "agent 1" "$work/d.txt" && { echo "FAIL skein run started processes despite ROS_DISCOVERY_SERVER"; fail=1; }
expect_refused "no server at ADDR" "server=127.0.0.1:7404: no Discovery Server answered there" \
  "$skein" run "$s" --discovery server=127.0.0.1:7404 --loopback --domain 59 --out "$work/d4"
# DDS Security: the PKI, and every file a role would give Fast DDS checked first, named when bad.
"$skein" pki init "$work/pki" --agents 2 > /dev/null; check "pki init" 0 $?
expect_refused "pki init over a PKI" "a Skein PKI: --force replaces it" "$skein" pki init "$work/pki" --agents 2
"$skein" pki init "$work/pki" --agents 2 --force > /dev/null; check "pki init --force over its own" 0 $?
mkdir -p "$work/mine" && echo mine > "$work/mine/notes"
expect_refused "pki init --force over a foreign folder" "not a PKI skein pki init wrote" \
  "$skein" pki init "$work/mine" --agents 2 --force
[ "$(cat "$work/mine/notes")" = mine ] || { echo "FAIL pki init --force touched a foreign file"; fail=1; }
cp -r "$work/pki" "$work/pki-gov" && sed -i 's/ENCRYPT</NONE</' "$work/pki-gov/governance.p7s"
expect_refused "tampered governance" "governance.p7s: the governance's signature does not verify against the CA" \
  "$skein" agent --id 1 --scenario "$s" --secure "$work/pki-gov" --loopback --domain 59 --set formation.count=2
cp -r "$work/pki" "$work/pki-perm" && sed -i 's/<topic>skein\/radar_track\*</<topic>*</' "$work/pki-perm/radar/permissions.p7s"
expect_refused "tampered permissions" "radar/permissions.p7s: the permissions's signature does not verify" \
  "$skein" radar --scenario "$s" --secure "$work/pki-perm" --loopback --domain 59 --set formation.count=2
expect_refused "an agent the PKI has no identity for" "no identity agent-3 (it has 2 agents" \
  "$skein" run "$s" --secure "$work/pki" --loopback --domain 59 --out "$work/d6" --set formation.count=3
expect_refused "inject --secure without --identity" "name one with --identity" \
  "$skein" inject --forge 1 --scenario "$s" --secure "$work/pki" --loopback --domain 59 --set formation.count=2
for d in d1 d2 d3 d4 d5 d6; do
  [ ! -e "$work/$d" ] || { echo "FAIL a refused run wrote $d"; fail=1; }
done

# swarm-bench --plot (docs/benchmarks.md#cost-curves-skein-swarm-bench---scale): the cost curves
# of a --scale report drawn from it (--plot-from), refusals before anything is measured or written.
cat > "$work/scale.json" <<'JSON'
{"scale": [
 {"agents": 5, "rate_hz": 20, "exit_code": 0, "cpu_us_per_agent_tick": 910, "cores": 0.12,
  "state_age_ms_p99": 50.5, "state_age_periods_p99": 1.01, "missed_deadlines": 0,
  "missed_deadlines_percent": 0, "agent_max_rss_mb": 20.0, "agent_max_pss_mb": 6.1,
  "supervisor_max_rss_mb": 31.5, "supervisor_max_pss_mb": 12.25, "launch_to_first_tick_s": 0.4},
 {"agents": 48, "rate_hz": 20, "exit_code": 1, "cpu_us_per_agent_tick": 2555, "cores": 1.96,
  "state_age_ms_p99": 12808, "state_age_periods_p99": 256, "missed_deadlines": 3000,
  "missed_deadlines_percent": 20, "agent_max_rss_mb": 73.5, "agent_max_pss_mb": 55.7,
  "launch_to_first_tick_s": -1}
]}
JSON
"$skein" swarm-bench --plot-from "$work/scale.json" --plot "$work/plot/curves.png" > "$work/p.txt" 2>&1
check "swarm-bench --plot-from draws the cost curves" 0 $?
for f in curves.png curves.png.dat curves.png.gp; do
  [ -s "$work/plot/$f" ] || { echo "FAIL swarm-bench --plot wrote no $f"; fail=1; }
done
head -c 8 "$work/plot/curves.png" | od -An -c | grep -q "P   N   G" ||
  { echo "FAIL swarm-bench --plot: curves.png is not a PNG"; fail=1; }
grep -q "^48 2555.* 1 NaN NaN$" "$work/plot/curves.png.dat" ||
  { echo "FAIL swarm-bench --plot: the failed 48-agent run (no supervisor figures: an older report) is not in the data: $(cat "$work/plot/curves.png.dat")"; fail=1; }
grep -q "^5 .* 0 31.500000 12.250000$" "$work/plot/curves.png.dat" ||
  { echo "FAIL swarm-bench --plot: the supervisor's memory is not in the data: $(cat "$work/plot/curves.png.dat")"; fail=1; }
before=$(md5sum < "$work/plot/curves.png")
expect_refused "swarm-bench --plot over an existing image" "exists (choose another name, or pass --force" \
  "$skein" swarm-bench --plot-from "$work/scale.json" --plot "$work/plot/curves.png"
[ "$(md5sum < "$work/plot/curves.png")" = "$before" ] || { echo "FAIL a refused --plot changed the image"; fail=1; }
expect_refused "swarm-bench --raw-rounds without --raw" "raw-rounds requires --raw" \
  "$skein" swarm-bench --raw-rounds 2
expect_refused "swarm-bench --raw-rounds 0" "raw-rounds: Value 0 not in range 1 to 20" \
  "$skein" swarm-bench --raw --raw-rounds 0
expect_refused "swarm-bench --plot without --scale" "give it with --scale N,... or --plot-from FILE" \
  "$skein" swarm-bench --plot "$work/plot/other.png"
echo '{"rtt_us": {}}' > "$work/not-scale.json"
expect_refused "swarm-bench --plot-from a report without scale" "not a swarm-bench --scale report" \
  "$skein" swarm-bench --plot-from "$work/not-scale.json" --plot "$work/plot/other.png"
echo '{"scale": [' > "$work/broken.json"
expect_refused "swarm-bench --plot-from broken JSON" "broken.json: not valid JSON" \
  "$skein" swarm-bench --plot-from "$work/broken.json" --plot "$work/plot/other.png"
[ ! -e "$work/plot/other.png" ] && [ ! -e "$work/plot/other.png.dat" ] ||
  { echo "FAIL a refused --plot wrote files"; fail=1; }

if [ $fail -ne 0 ]; then echo "cli_test: FAILED"; exit 1; fi
echo "cli_test: all checks passed"
