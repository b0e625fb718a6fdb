#!/usr/bin/env bash
# Process test: agent AGENT is taken out by FAULTS, in lockstep — stopped longer than the lease
# (stop:A@T+Ds), or killed and restarted (kill:A@T,restart:A@T2). Every other agent declares it
# lost; when it is back it asks to rejoin, the coordinator answers, and it flies on as a group of
# its own (agent_rejoined): its rows stop at the loss and start again at the rejoin tick, up to
# the end, and it ends its run with exit code 0. Other agents killed by FAULTS before it
# (kill:B@T0) are gone when it restarts: they neither report it lost, nor can its discovery ever
# match them, so it must complete without them and declare them lost itself.
# Usage: fault_rejoin.sh SKEIN SCENARIO DOMAIN AGENT FAULTS [--set k=v ...]
skein=$1 scenario=$2 domain=$3 agent=$4 faults=$5
shift 5
. "$(dirname "$0")/common.sh"

fly_with_faults 20 "$faults" "$@"
grep -Eq "^FAULT (stop|restart):${agent}@.*(SIGCONT|started again)" "$work/run.log" ||
  fail "the agent was not resumed or restarted"
ev="$work/run/events.csv"
states="$work/run/states.csv"
agents=$(agent_ids "$states")
gone=$(printf '%s\n' "${faults//,/$'\n'}" | sed -n 's/^kill:\([0-9][0-9]*\)@.*/\1/p' | grep -vx "$agent")
for a in $agents; do
  [ "$a" = "$agent" ] && continue
  printf '%s\n' $gone | grep -qx "$a" && continue
  has_event "$ev" agent_lost "$agent" "by agent $a" || fail "agent $a did not report agent $agent lost"
done
for b in $gone; do
  grep -Eq "^agent $agent: discovery complete after .* without agents ([0-9]+,)*$b(,|:)" "$work/run.log" ||
    fail "the restarted agent $agent did not complete its discovery without the lost agent $b"
  grep -Eq "^agent $agent: agent $b lost at tick [0-9]+: never heard" "$work/run.log" ||
    fail "the restarted agent $agent did not declare the lost agent $b lost"
done
grep -q "agent $agent: rejoining at tick" "$work/run.log" || fail "agent $agent did not rejoin"
case $faults in
  *restart:*) grep -Eq "^fault restart:$agent@[^ ]* +fired at .*; started again with --rejoin; rejoined at t=" \
    "$work/run.log" || fail "the launcher's report does not say that the restarted agent $agent rejoined" ;;
esac
line=$(grep ",agent_rejoined," "$ev") || fail "events.csv has no agent_rejoined event"
echo "rejoined: $line"
back=$(csv_awk 'col("event") == "agent_rejoined" { print col("tick") }' "$ev")
last=$(csv_awk '{ t = col("tick") } END { print t }' "$states")
rows=$(csv_awk -v a="$agent" -v b="$back" 'col("id") == a && col("tick") >= b' "$states" | wc -l)
gap=$(csv_awk -v a="$agent" 'col("id") == a { k = col("tick"); if (p != "" && k != p + 1) print p + 1 ".." k - 1; p = k }' "$states")
echo "agent $agent: rows missing for ticks $gap; $rows rows from the rejoin tick $back to the last tick $last"
[ -n "$gap" ] || fail "agent $agent has no hole in its rows: it was never out"
[ "$rows" -eq $((last - back + 1)) ] || fail "agent $agent does not have a row for every tick from its rejoin on"
grep -Eq "^agent $agent( \(restarted\))? +0 " "$work/run.log" ||
  fail "agent $agent did not end its run with exit code 0"
check_no_processes "$domain"
echo "fault_rejoin: agent $agent ($faults) lost, then back as a group of its own"
