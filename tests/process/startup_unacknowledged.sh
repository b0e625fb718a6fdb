#!/usr/bin/env bash
# Process test: no agent flies past tick 0 before every state reader it matched has acknowledged
# tick 0 (docs/known-problems.md, "the stalled start"). The supervisor is outside the lockstep
# barrier: a supervisor whose reader matched late used to find tick 0 gone from the writers'
# history, and its record stalled there. Here the supervisor is frozen (SIGSTOP) once discovery is
# done and before the radar lets the swarm start: every agent must report that it waits for
# tick 0 to be acknowledged, and only after SIGCONT may the swarm fly. The run folder then equals
# skein sim's.
# Usage: startup_unacknowledged.sh SKEIN SCENARIO DOMAIN [--set k=v ...]
skein=$1 scenario=$2 domain=$3
shift 3
. "$(dirname "$0")/common.sh"
pids=()
sup=
on_exit() {
  [ -n "$sup" ] && kill -CONT "$sup" 2> /dev/null
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  wait 2> /dev/null
}
common=(--scenario "$scenario" --domain "$domain" --loopback --stall-timeout 20 --startup-timeout 60 "$@")

# wait_for COUNT PATTERN SECONDS FILE...: until COUNT of the FILEs hold a line matching PATTERN.
wait_for() {
  local want=$1 pattern=$2 secs=$3
  shift 3
  local deadline=$((SECONDS + secs)) have
  while :; do
    have=$(grep -l -- "$pattern" "$@" 2> /dev/null | wc -l)
    [ "$have" -ge "$want" ] && return 0
    [ $SECONDS -ge $deadline ] && return 1
    sleep 0.1
  done
}

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || [ $? -eq 3 ] || fail "skein sim failed"
ids=$(agent_ids "$work/sim/states.csv")
n=$(echo $ids | wc -w)

"$skein" supervisor "${common[@]}" --out "$work/run" --no-plots > "$work/supervisor.log" 2>&1 &
sup=$!
pids+=($sup)
agent_logs=()
for id in $ids; do
  "$skein" agent "${common[@]}" --id "$id" > "$work/agent$id.log" 2>&1 &
  pids+=($!)
  agent_logs+=("$work/agent$id.log")
done
# The agents wait for the radar. Both sides of every match with the supervisor must be made
# before it is frozen (discovery is asymmetric): its reader has matched every agent's writer,
# and every agent's writer every reader, the supervisor's included (the agents say where their
# discovery stands once it took a second).
fail_log="$work/supervisor.log"
wait_for 1 "agent_state writers of all $n agents matched" 60 "$work/supervisor.log" ||
  fail "the supervisor did not match the $n agents' state writers within 60 s"
fail_log=
# Every reader but the radar's, which is not started yet: the agents' and the supervisor's.
readers=$((n + 1))
wait_for "$n" "discovery: .* $readers of $((n + 2)) state readers matched" 60 "${agent_logs[@]}" || {
  show_logs "${agent_logs[@]}"
  fail "not every agent's writer matched the $readers state readers of the agents and the supervisor within 60 s"
}
kill -STOP "$sup"
echo "ok   the supervisor and the $n agents matched each other, then the supervisor was stopped"
"$skein" radar "${common[@]}" > "$work/radar.log" 2>&1 &
pids+=($!)
wait_for "$n" "tick 0 not yet acknowledged" 30 "${agent_logs[@]}" || {
  show_logs "${agent_logs[@]}"
  fail "not every agent waited for the stopped supervisor to acknowledge tick 0"
}
echo "ok   all $n agents wait at tick 0 for the stopped supervisor"
kill -CONT "$sup"
sup=
reap_roles
for c in "${codes[@]}"; do
  [ "$c" -eq 0 ] || [ "$c" -eq 3 ] || fail "exit codes (supervisor, agents, radar): ${codes[*]}"
done
wait_for "$n" "tick 0 acknowledged by every state reader" 1 "${agent_logs[@]}" ||
  fail "not every agent said when tick 0 was acknowledged"
"$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" || { cat "$work/cmp.txt"; fail "the run differs from skein sim"; }
check_no_processes "$domain"
echo "startup_unacknowledged: the swarm waited at tick 0 for the stopped supervisor; the run equals skein sim"
