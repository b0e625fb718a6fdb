#!/usr/bin/env bash
# Process test of fault injection: `skein run --faults kill:ID@T` SIGKILLs one agent process at
# simulated time T. Every other agent must detect the loss (an agent_lost event from each, in
# events.csv and faults.json), the lockstep barrier must stop waiting for it, the survivors must
# reach the goal with no violation of R_p (exit code 0), the dead agent's rows must end, and a
# killed leader must get a successor (leader_changed). Wall-clock figures (detection latency) are
# printed, never asserted: `skein faults` measures them.
# Usage: fault_kill.sh SKEIN SCENARIO DOMAIN AGENT TIME [--set k=v ...]
set -u
skein=$1 scenario=$2 domain=$3 victim=$4 at=$5
shift 5
work=$(mktemp -d)
cleanup() { rm -rf "$work"; }
trap cleanup EXIT
. "$(dirname "$0")/common.sh"

run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots \
  --domain "$domain" --loopback --stall-timeout 10 --faults "kill:$victim@${at}s" "$@"
[ $rc -eq 0 ] || fail "skein run exited $rc (3: a violation)"
grep -q "^FAULT kill:$victim@" "$work/run.log" || fail "the fault was not fired"
[ -f "$work/run/faults.json" ] || fail "no faults.json in the run folder"
agents=$(awk -F, 'NR > 1 { print $3 }' "$work/run/states.csv" | sort -un)
for a in $agents; do
  [ "$a" = "$victim" ] && continue
  grep -q "agent_lost,[^,]*,$victim,.*by agent $a" "$work/run/events.csv" ||
    fail "agent $a did not report agent $victim lost (events.csv)"
done
echo "ok   every survivor reported agent $victim lost"
last_all=$(awk -F, 'NR > 1 { if ($1 > m) m = $1 } END { print m }' "$work/run/states.csv")
last_victim=$(awk -F, -v v="$victim" 'NR > 1 && $3 == v { if ($1 > m) m = $1 } END { print m }' \
  "$work/run/states.csv")
[ "$last_victim" -lt "$last_all" ] || fail "agent $victim's rows do not end (last $last_victim of $last_all)"
echo "ok   agent $victim's rows end at tick $last_victim (the run at $last_all)"
# Survivors at the goal: their last row says arrived (column 18).
for a in $agents; do
  [ "$a" = "$victim" ] && continue
  arrived=$(awk -F, -v v="$a" 'NR > 1 && $3 == v { x = $18 } END { print x }' "$work/run/states.csv")
  [ "$arrived" = "1" ] || fail "agent $a did not reach the goal (arrived=$arrived)"
done
echo "ok   every survivor reached the goal, no violation"
if [ "${EXPECT_LEADER_CHANGE:-0}" = 1 ]; then
  grep -q "leader_changed" "$work/run/events.csv" || fail "the leader died and no leader_changed event"
  echo "ok   a new leader took over"
fi
grep -E "^fault " "$work/run.log" || true
check_no_processes "$domain"
echo "fault_kill: agent $victim killed at ${at} s: detected by all, survivors at the goal"
