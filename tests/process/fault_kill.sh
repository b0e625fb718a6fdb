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
check_kill_outcome "$work/run" "$victim"
if [ "${EXPECT_LEADER_CHANGE:-0}" = 1 ]; then
  grep -q "leader_changed" "$work/run/events.csv" || fail "the leader died and no leader_changed event"
  echo "ok   a new leader took over"
fi
grep -E "^fault " "$work/run.log" || true
check_no_processes "$domain"
echo "fault_kill: agent $victim killed at ${at} s: detected by all, survivors at the goal"
