#!/usr/bin/env bash
# Process test: real time over a degraded link (--link ... in the arguments), with agent AGENT
# stopped longer than the lease (FAULT, e.g. stop:2@15s+1.5s): every other agent declares it
# lost; when it is heard again each admits it again, and it learns from its leader's repeated
# decision that it was dropped and flies on as a group of its own. No R_p violation, exit 0.
# Usage: realtime_false_loss.sh SKEIN SCENARIO DOMAIN AGENT FAULT SPEEDUP [--set k=v ...]
skein=$1 scenario=$2 domain=$3 agent=$4 faults=$5 speedup=$6
shift 6
. "$(dirname "$0")/common.sh"

fly_with_faults 20 "$faults" --mode realtime --speedup "$speedup" "$@"
grep -Eq "^FAULT stop:${agent}@.*SIGCONT" "$work/run.log" || fail "the agent was not resumed"
ev="$work/run/events.csv"
agents=$(agent_ids "$work/run/states.csv")
for a in $agents; do
  [ "$a" = "$agent" ] && continue
  has_event "$ev" agent_lost "$agent" "by agent $a" || fail "agent $a did not report agent $agent lost"
  grep -q "^agent $a: agent $agent heard again at tick .*: admitted again" "$work/run.log" ||
    fail "agent $a did not admit agent $agent again"
done
if ! grep -q "^agent $agent: its leader no longer counts it" "$work/run.log"; then
  grep -E "^agent $agent:|^FAULT|declared lost|agent_lost" "$work/run.log" | tail -n 30
  fail "agent $agent did not learn that it was dropped"
fi
grep -E "heard again|no longer counts" "$work/run.log"
grep -q '"violations": 0' "$work/run/summary.json" || fail "summary.json reports violations"
check_no_processes "$domain"
echo "realtime_false_loss: agent $agent ($faults) lost, heard again, admitted again"
