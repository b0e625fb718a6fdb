#!/usr/bin/env bash
# Process test: the radar SIGKILLed during the avoidance manoeuvre. No process crashes; every
# agent logs and publishes radar_silent (events.csv); the agents hold the last tracks, then follow
# the guidance's dropout rule, and all reach the goal with no violation of R_p (exit code 0).
# Usage: fault_radar_kill.sh SKEIN SCENARIO DOMAIN TIME [--set k=v ...]
set -u
skein=$1 scenario=$2 domain=$3 at=$4
shift 4
work=$(mktemp -d)
cleanup() { rm -rf "$work"; }
trap cleanup EXIT
. "$(dirname "$0")/common.sh"

run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots \
  --domain "$domain" --loopback --stall-timeout 10 --faults "kill:radar@${at}s" "$@"
[ $rc -eq 0 ] || fail "skein run exited $rc (3: a violation)"
grep -q "^FAULT kill:radar@" "$work/run.log" || fail "the fault was not fired"
agents=$(awk -F, 'NR > 1 { print $3 }' "$work/run/states.csv" | sort -un)
for a in $agents; do
  grep -q "radar_silent,.*by agent $a\"" "$work/run/events.csv" ||
    fail "agent $a did not report the radar silent (events.csv)"
  arrived=$(awk -F, -v v="$a" 'NR > 1 && $3 == v { x = $18 } END { print x }' "$work/run/states.csv")
  [ "$arrived" = "1" ] || fail "agent $a did not reach the goal (arrived=$arrived)"
done
echo "ok   every agent reported the radar silent and reached the goal, no violation"
check_no_processes "$domain"
echo "fault_radar_kill: the radar killed at ${at} s: logged by all, the swarm flew on"
