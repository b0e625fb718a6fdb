#!/usr/bin/env bash
# Process test of fault injection: `skein run --faults kill:ID@T` SIGKILLs one agent process at
# simulated time T. Every other agent must detect the loss (an agent_lost event from each, in
# events.csv and faults.json), the lockstep barrier must stop waiting for it, the survivors must
# reach the goal with no violation of R_p (exit code 0), the dead agent's rows must end, and a
# killed leader must get a successor (leader_changed). Wall-clock figures (detection latency) are
# printed, never asserted: `skein faults` measures them.
# TIME "start": the kill strikes at the start (kill:ID@start, once every agent's state of tick 0
# is heard), when a peer may not have the victim's yet; every survivor must still declare it (the
# stall timeout in STALL_TIMEOUT, 10 s unless set, must leave room for the start grace, half of
# it).
# Usage: fault_kill.sh SKEIN SCENARIO DOMAIN AGENT TIME [--set k=v ...]
skein=$1 scenario=$2 domain=$3 victim=$4 at=$5
shift 5
. "$(dirname "$0")/common.sh"

if [ "$at" = start ]; then fault="kill:$victim@start"; else fault="kill:$victim@${at}s"; fi
fly_with_faults "${STALL_TIMEOUT:-10}" "$fault" "$@"
grep -q "^FAULT kill:$victim@" "$work/run.log" || fail "the fault was not fired"
[ -f "$work/run/faults.json" ] || fail "no faults.json in the run folder"
check_kill_outcome "$work/run" "$victim"
if [ "${EXPECT_LEADER_CHANGE:-0}" = 1 ]; then
  grep -q "leader_changed" "$work/run/events.csv" || fail "the leader died and no leader_changed event"
  echo "ok   a new leader took over"
fi
grep -E "^fault " "$work/run.log" || true
echo "     survivors that never heard agent $victim: $(grep -c "agent $victim lost at tick [0-9]*: never heard" "$work/run.log")"
check_no_processes "$domain"
echo "fault_kill: agent $victim killed at ${at} s: detected by all, survivors at the goal"
