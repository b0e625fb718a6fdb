#!/usr/bin/env bash
# Process test: a peer that dies while every process is still discovering
# (docs/known-problems.md#dies-during-discovery, network.md#gone). The roles are started by hand;
# every one but agent 3 rebuilds its participant once its discovery is complete, or after a
# second (the test hook SKEIN_TEST_REBUILD), and agent 3 is SIGKILLed as soon as the first of them
# says so. No rebuilt participant can match agent 3 again, and nobody has flown on, so nothing
# but agent 3's participant being gone tells them to stop waiting: before that rule, every process
# rebuilt three times and timed out (exit 1). Now each completes its discovery without agent 3
# once its participant has been gone for 8 s, declares it lost (never heard) and the swarm flies
# on without it to the end of the run.
# Usage: dies_during_discovery.sh SKEIN SCENARIO DOMAIN [--set k=v ...]
skein=$1 scenario=$2 domain=$3
shift 3
. "$(dirname "$0")/common.sh"
pids=()
on_exit() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  wait 2> /dev/null
}
common=(--scenario "$scenario" --domain "$domain" --loopback "$@")
dead=3

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || [ $? -eq 3 ] || fail "skein sim failed"
ids=$(agent_ids "$work/sim/states.csv")
echo " $(echo $ids) " | grep -q " $dead " || fail "the scenario has no agent $dead"

rebuild="radar,supervisor"
for id in $ids; do [ "$id" = "$dead" ] || rebuild="$rebuild,agent $id"; done
# attempt N: one start as above, in $work/N; leaves the survivors' logs in survivor_logs and
# their exit codes in codes.
attempt() {
  local dir="$work/$1" id dead_pid deadline
  mkdir -p "$dir"
  SKEIN_TEST_REBUILD="$rebuild" "$skein" supervisor "${common[@]}" --out "$dir/run" --no-plots \
    > "$dir/supervisor.log" 2>&1 &
  pids+=($!)
  SKEIN_TEST_REBUILD="$rebuild" "$skein" radar "${common[@]}" > "$dir/radar.log" 2>&1 &
  pids+=($!)
  survivor_logs=("$dir/supervisor.log" "$dir/radar.log")
  for id in $ids; do
    if [ "$id" = "$dead" ]; then
      "$skein" agent "${common[@]}" --id "$id" > "$dir/dead.log" 2>&1 &
      dead_pid=$!
    else
      SKEIN_TEST_REBUILD="$rebuild" "$skein" agent "${common[@]}" --id "$id" > "$dir/agent$id.log" 2>&1 &
      pids+=($!)
      survivor_logs+=("$dir/agent$id.log")
    fi
  done
  deadline=$((SECONDS + 60))
  until grep -q "rebuilding its participant" "${survivor_logs[@]}" 2> /dev/null; do
    [ $SECONDS -lt $deadline ] || { show_logs "${survivor_logs[@]}"; fail "nobody rebuilt within 60 s"; }
    sleep 0.005
  done
  kill -9 "$dead_pid"
  wait "$dead_pid" 2> /dev/null
  echo "ok   agent $dead SIGKILLed as the first process rebuilt its participant (attempt $1)"
  reap_roles  # (it shows $work/*.log: none; the attempt's logs follow)
  show_logs "${survivor_logs[@]}"
}
# A survivor whose participants never discovered agent 3 before it died (a lost announcement:
# 1 of 15 runs by hand) cannot tell it from an agent not started yet, waits and times out, saying
# so: that start is tried again, up to 5 times. Any other failure fails the test.
for n in 1 2 3 4 5; do
  attempt "$n"
  run="$work/$n/run"
  bad=0
  for c in "${codes[@]}"; do [ "$c" -eq 0 ] || bad=1; done
  [ "$bad" = 0 ] && break
  if [ "$n" -lt 5 ] && grep -q "agent $dead's participant: never discovered" "${survivor_logs[@]}"; then
    echo "note a survivor never discovered agent $dead before it died: trying again"
    continue
  fi
  grep -h "timed out\|waited" "${survivor_logs[@]}"
  fail "exit codes (supervisor, radar, agents): ${codes[*]}"
done
echo "ok   every survivor exited 0"
# A process whose rebuilt participant still matched agent 3 before the SIGKILL (the first one to
# rebuild, a few milliseconds ahead) completes as usual and declares it never heard; the others
# cannot complete without the rule.
gave_up=$(grep -l "discovery complete .*without agents $dead: their participants are gone" \
  "${survivor_logs[@]}" | wc -l)
[ "$gave_up" -ge 1 ] || fail "no survivor completed its discovery without agent $dead"
echo "ok   $gave_up of ${#survivor_logs[@]} survivors completed their discovery without agent $dead, gone"
for id in $ids; do
  [ "$id" = "$dead" ] && continue
  has_event "$run/events.csv" agent_lost "$dead" "never_heard last_tick=0 by agent $id" ||
    fail "agent $id did not report agent $dead lost (never heard)"
  want=$(last_of "$work/sim/states.csv" "$id" tick)
  got=$(last_of "$run/states.csv" "$id" tick)
  [ "$got" = "$want" ] || fail "agent $id's record ends at tick ${got:-none}, skein sim's at $want"
done
echo "ok   every other agent declared agent $dead lost at tick 0 and flew to the end ($want ticks)"
check_no_processes "$domain"
echo "dies_during_discovery: the swarm flew on without agent $dead, which died while everyone discovered"
