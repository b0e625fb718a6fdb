#!/usr/bin/env bash
# Process test: with the machine busy (HOGS busy-looping shell processes of the test's own, on top
# of the swarm), a healthy agent is never declared lost and the radar never reported silent:
#  1. lockstep, agent 4 SIGKILLed at KILL s: agent_lost reports name agent 4 only;
#  2. real time at 50 Hz x2, no fault: no agent_lost or radar_silent at all.
# The --set overrides apply to both runs.
# Usage: no_false_loss_under_load.sh SKEIN SCENARIO DOMAIN HOGS KILL [--set k=v ...]
skein=$1 scenario=$2 domain=$3 hogs=$4 kill_at=$5
shift 5
. "$(dirname "$0")/common.sh"
hog_pids=()
on_exit() {
  for p in "${hog_pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${hog_pids[@]}"; do wait "$p" 2>/dev/null; done
}

for _ in $(seq "$hogs"); do
  sh -c 'while :; do :; done' &
  hog_pids+=($!)
done
echo "load: ${#hog_pids[@]} busy-looping processes (PIDs ${hog_pids[*]}) on $(nproc) cores"

# false_reports EVENTS_CSV KILLED: agent_lost of anyone but KILLED, and radar_silent reports.
false_reports() {
  csv_awk -v k="$2" '(col("event") == "agent_lost" && col("agent") != k) || col("event") == "radar_silent"' "$1"
}

run_skein_with_retry "$work/lock.log" "$scenario" --out "$work/lock" --force --no-plots \
  --domain "$domain" --loopback --stall-timeout 20 --faults "kill:4@${kill_at}s" "$@"
[ $rc -eq 0 ] || fail "lockstep under load: skein run exited $rc"
has_event "$work/lock/events.csv" agent_lost 4 "" || fail "the killed agent 4 was not reported lost"
bad=$(false_reports "$work/lock/events.csv" 4)
[ -z "$bad" ] || { echo "$bad"; fail "lockstep under load: false losses"; }
echo "ok   lockstep under load: only the killed agent 4 was reported lost"

run_skein_with_retry "$work/rt.log" "$scenario" --out "$work/rt" --force --no-plots \
  --domain "$domain" --loopback --stall-timeout 20 --mode realtime --rate 50 --speedup 2 \
  "$@"
[ $rc -eq 0 ] || fail "real time under load: skein run exited $rc"
bad=$(false_reports "$work/rt/events.csv" none)
[ -z "$bad" ] || { echo "$bad"; fail "real time under load: false losses"; }
grep -o '"missed_deadlines": [0-9]*' "$work/rt/summary.json" | head -1
echo "ok   real time under load: nobody reported lost"
check_no_processes "$domain"
echo "no_false_loss_under_load: $hogs busy processes, no false loss in lockstep or real time"
