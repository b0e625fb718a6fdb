#!/usr/bin/env bash
# Process test: the radar SIGKILLed during the avoidance manoeuvre. No process crashes; every
# agent logs and publishes radar_silent (events.csv); the agents hold the last tracks, then follow
# the guidance's dropout rule, and all reach the goal with no violation of R_p (exit code 0).
# Usage: fault_radar_kill.sh SKEIN SCENARIO DOMAIN TIME [--set k=v ...]
skein=$1 scenario=$2 domain=$3 at=$4
shift 4
. "$(dirname "$0")/common.sh"

fly_with_faults 10 "kill:radar@${at}s" "$@"
grep -q "^FAULT kill:radar@" "$work/run.log" || fail "the fault was not fired"
agents=$(agent_ids "$work/run/states.csv")
for a in $agents; do
  has_event "$work/run/events.csv" radar_silent "" "by agent $a" ||
    fail "agent $a did not report the radar silent (events.csv)"
  arrived=$(last_of "$work/run/states.csv" "$a" arrived)
  [ "$arrived" = "1" ] || fail "agent $a did not reach the goal (arrived=$arrived)"
done
echo "ok   every agent reported the radar silent and reached the goal, no violation"
check_no_processes "$domain"
echo "fault_radar_kill: the radar killed at ${at} s: logged by all, the swarm flew on"
