#!/usr/bin/env bash
# Process test: while `skein run` flies in lockstep, `skein inject` publishes bad AgentState
# samples on the same domain (a NaN position, an unknown agent id, a tick going backwards,
# another scenario hash). Every kind must be rejected and counted by the receive gates (their
# log lines), and the flight must be unchanged: states.csv equal to `skein sim`'s. The
# injector's participant is not agent 1's (the port plan's id), and the gate checks that before
# the order of ticks: its backwards tick is foreign_writer (tick_backwards is for the agent's own
# participant going back: ReceiveGate unit tests).
# Usage: bad_samples_rejected.sh SKEIN SCENARIO DOMAIN [--set k=v ...]
skein=$1 scenario=$2 domain=$3
shift 3
. "$(dirname "$0")/common.sh"
fail_log="$work/run.log"
run_pid=""
on_exit() { [ -n "$run_pid" ] && kill "$run_pid" 2> /dev/null; wait 2> /dev/null; }

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || fail "skein sim failed"
# A stalled start (the known discovery race, see lockstep_equals_sim.sh) is shown and retried once.
run_beside_injector "" "$@"
[ $inject_rc -eq 0 ] || fail "skein inject failed"
[ $rc -eq 0 ] || fail "skein run exited $rc"
for reason in non_finite unknown_agent foreign_writer scenario_hash; do
  grep -q "rejected agent_state ($reason" "$work/run.log" || fail "no '$reason' rejection logged"
  echo "ok   rejected: $reason ($(grep -c "rejected agent_state ($reason" "$work/run.log") log lines)"
done
# The counts reach summary.json, per process: every reader of agent states (the agents, the radar,
# the supervisor) rejected every kind.
awk -v reasons="non_finite unknown_agent foreign_writer scenario_hash" '
  /"rejects": \{/ { in_rejects = 1 }
  in_rejects && match($0, /"(agent [0-9]+|radar|supervisor)": \{/) {
    proc = substr($0, RSTART + 1, RLENGTH - 5)
  }
  in_rejects && proc != "" && match($0, /"[a-z_]+": [0-9]+/) {
    split(substr($0, RSTART, RLENGTH), kv, "\": ")
    n[proc, substr(kv[1], 2)] = kv[2] + 0
  }
  END {
    split(reasons, rs, " ")
    for (i = 1; i <= 5; i++) procs[i] = "agent " i
    procs[6] = "radar"
    procs[7] = "supervisor"
    for (p = 1; p <= 7; p++)
      for (r in rs)
        if (n[procs[p], rs[r]] <= 0) { print "no " rs[r] " rejects of " procs[p]; bad = 1 }
    exit bad
  }' "$work/run/summary.json" || fail "summary.json rejects: not every process counted every kind"
echo "ok   summary.json rejects: every process counted every kind"
"$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" || { cat "$work/cmp.txt"; fail "the flight changed"; }
echo "bad_samples_rejected: every bad kind rejected, the flight is unchanged"
