#!/usr/bin/env bash
# Process test of fault injection: `skein run --faults kill:ID@T` SIGKILLs one agent process at
# simulated time T. Every other agent must detect the loss (an agent_lost event from each, in
# events.csv and faults.json), the lockstep barrier must stop waiting for it, the survivors must
# reach the goal with no violation of R_p (exit code 0), the dead agent's rows must end, and a
# killed leader must get a successor (leader_changed). Wall-clock figures (detection latency) are
# printed, never asserted: `skein faults` measures them.
# Usage: fault_kill.sh SKEIN SCENARIO DOMAIN AGENT TIME [--set k=v ...]
skein=$1 scenario=$2 domain=$3 victim=$4 at=$5
shift 5
. "$(dirname "$0")/common.sh"

fly_with_faults 10 "kill:$victim@${at}s" "$@"
grep -q "^FAULT kill:$victim@" "$work/run.log" || fail "the fault was not fired"
[ -f "$work/run/faults.json" ] || fail "no faults.json in the run folder"
states="$work/run/states.csv"
agents=$(agent_ids "$states")
for a in $agents; do
  [ "$a" = "$victim" ] && continue
  has_event "$work/run/events.csv" agent_lost "$victim" "by agent $a" ||
    fail "agent $a did not report agent $victim lost (events.csv)"
done
echo "ok   every survivor reported agent $victim lost"
last_all=$(csv_awk '{ if (col("tick") > m) m = col("tick") } END { print m }' "$states")
last_victim=$(csv_awk -v v="$victim" 'col("id") == v { if (col("tick") > m) m = col("tick") } END { print m }' \
  "$states")
[ "$last_victim" -lt "$last_all" ] || fail "agent $victim's rows do not end (last $last_victim of $last_all)"
echo "ok   agent $victim's rows end at tick $last_victim (the run at $last_all)"
# Survivors at the goal: their last row says arrived.
for a in $agents; do
  [ "$a" = "$victim" ] && continue
  arrived=$(last_of "$states" "$a" arrived)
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
