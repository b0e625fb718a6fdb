#!/usr/bin/env bash
# Process test: STATIC endpoint discovery (`skein run --discovery static`,
# docs/distributed.md#static-endpoint-discovery), on DDS domain DOMAIN (64: its own).
# 1. Lockstep with the file the launcher writes equals `skein sim`; every agent says it
#    discovered statically; the file is gone after the run.
# 2. Agent 4 killed and restarted: the restarted process reads the file again and rejoins.
# 3. What static discovery cannot do is refused before anything starts, naming it: without
#    --loopback, and an agent started by hand without the file.
# Usage: static_discovery.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"

"$skein" sim "$scenario" --out "$work/sim" --no-plots --set time.duration_s=30 > "$work/sim.log" ||
  { cat "$work/sim.log"; fail "skein sim failed"; }

# 1. The launcher's file.
run_skein_with_retry "$work/run1.log" "$scenario" --out "$work/run1" --no-plots --loopback \
  --domain "$domain" --discovery static --stall-timeout 10 --set time.duration_s=30
[ $rc -eq 0 ] || fail "skein run --discovery static exited $rc"
file=$(sed -n 's/^skein run: static endpoint discovery from \(.*\)$/\1/p' "$work/run1.log")
[ -n "$file" ] || fail "the launcher did not say where its static endpoint discovery file is"
n=$(grep -c "discovery complete after .* (static discovery)" "$work/run1.log")
[ "$n" -eq 5 ] || fail "$n of 5 agents said they discovered by static endpoint discovery"
"$skein" compare "$work/sim" "$work/run1" > "$work/compare.log" ||
  { cat "$work/compare.log"; fail "states.csv differs from skein sim"; }
cmp -s "$work/sim/events.csv" "$work/run1/events.csv" || fail "events.csv differs from skein sim"
[ ! -e "$file" ] || fail "the static endpoint discovery file $file is still there after the run"
check_no_processes "$domain"
echo "ok: lockstep with static endpoint discovery equals skein sim"

# 2. A killed agent restarted with --rejoin: its new participant has the same name and ids.
run_skein_with_retry "$work/run2.log" "$scenario" --out "$work/run2" --no-plots --loopback \
  --domain "$domain" --discovery static --stall-timeout 10 --set time.duration_s=30 \
  --faults kill:4@10s,restart:4@14s
[ $rc -eq 0 ] || fail "skein run --discovery static with a restart exited $rc"
grep -q ",agent_rejoined," "$work/run2/events.csv" || fail "the restarted agent did not rejoin"
grep -Eq "^agent 4 \(restarted\) +0 " "$work/run2.log" ||
  fail "the restarted agent 4 did not end its run with exit code 0"
check_no_processes "$domain"
echo "ok: a restarted agent rejoins with static endpoint discovery"

# 3. Refusals, each before any process starts.
"$skein" run "$scenario" --out "$work/run3" --no-plots --domain "$domain" --discovery static \
  > "$work/run3.log" 2>&1
rc=$?
[ $rc -eq 2 ] || { cat "$work/run3.log"; fail "--discovery static without --loopback: exit $rc, not 2"; }
grep -q "error: --discovery static works with --loopback only" "$work/run3.log" ||
  { cat "$work/run3.log"; fail "--discovery static without --loopback: the error does not say why"; }
[ ! -e "$work/run3" ] || fail "a refused run left its folder"
"$skein" agent --id 1 --scenario "$scenario" --loopback --domain "$domain" --no-supervisor \
  --discovery static --startup-timeout 3 > "$work/agent.log" 2>&1
rc=$?
[ $rc -ne 0 ] || fail "an agent started with --discovery static and no file"
grep -q "needs the file, static=FILE" "$work/agent.log" ||
  { cat "$work/agent.log"; fail "an agent without the file: the error does not say what is missing"; }
check_no_processes "$domain"
echo "ok: what static endpoint discovery cannot do is refused, naming it"
echo "static_discovery: every check passed"
