#!/usr/bin/env bash
# Process test: a process that rebuilds its participant at the start (app::StuckDiscovery). Fast
# DDS 2.9.1 now and then leaves an endpoint pair unmatched for good: with DDS Security a pair
# whose key exchange never completes (docs/known-problems.md#secure-discovery-stalls), and
# without it a match that one side has and the other never gets
# (docs/known-problems.md#one-sided-matches). The process that waits on it drops its
# participant and builds a new one. The miss cannot be made to happen on demand, so the test hook
# SKEIN_TEST_REBUILD makes the named processes rebuild once, a second after they built their
# first participant, which is what the miss's victim does 3 s later. The rest of the swarm sees
# a participant leave and another, of the same identity (the same participant id without
# security), arrive while it waits at tick 0.
#   1. agent 3, the radar and the supervisor rebuild: each says so, the run exits 0 with a
#      complete record, and the flight equals skein sim's.
#   2. the launcher's watcher (it exists with a fault plan) rebuilds: the fault still fires at its
#      time and every survivor reports the loss.
# MODE: secure (--secure: discovery by unicast on loopback) or plain (discovery by multicast).
# Usage: rebuild.sh SKEIN SCENARIO DOMAIN MODE [--set k=v ...]
skein=$1 scenario=$2 domain=$3 mode=$4
shift 4
. "$(dirname "$0")/common.sh"

case "$mode" in
  secure) security=(--secure) ;;
  plain) security=() ;;
  *) fail "MODE must be secure or plain, not '$mode'" ;;
esac
"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || fail "skein sim failed"

# 1. Roles that publish (agent 3, the radar) and the supervisor, which only reads.
export SKEIN_TEST_REBUILD="agent 3,radar,supervisor"
run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots --domain "$domain" \
  --loopback "${security[@]}" "$@"
[ $rc -eq 0 ] || fail "skein run ${security[*]} exited $rc"
for who in "agent 3" radar supervisor; do
  [ "$(grep -c "^$who: rebuilding its participant (1 of 3): .*forced by SKEIN_TEST_REBUILD" \
    "$work/run.log")" -eq 1 ] || fail "$who did not rebuild its participant once"
done
grep -q "^agent 3: discovery complete after .*, after [1-3] participant rebuilds*$" "$work/run.log" ||
  fail "agent 3 did not complete its discovery after the rebuild"
echo "ok   agent 3, the radar and the supervisor rebuilt their participants, once each as forced"
# The race itself may strike a process too (or a forced one again): shown, not a failure.
grep "rebuilding its participant" "$work/run.log" | grep -v "forced by SKEIN_TEST_REBUILD" |
  sed 's/^/note /'

grep -q '"complete": true' "$work/run/summary.json" || fail "the supervisor's record is not complete"
"$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" ||
  { cat "$work/cmp.txt"; fail "the flight changed after the rebuilds"; }
echo "ok   the flight equals skein sim's"
check_no_processes "$domain"

# 2. The watcher, with a fault plan: agent 4 killed at 3 s.
export SKEIN_TEST_REBUILD="watcher"
run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run2" --force --no-plots --domain "$domain" \
  --loopback "${security[@]}" --stall-timeout 10 --faults "kill:4@3s" "$@"
[ $rc -eq 0 ] || fail "skein run ${security[*]} --faults exited $rc"
grep -q "^skein run: the watcher: rebuilding its participant (1 of 3)" "$work/run.log" ||
  fail "the watcher did not rebuild its participant"
grep -q "^FAULT kill:4@" "$work/run.log" || fail "the fault was not fired"
for a in $(agent_ids "$work/run2/states.csv"); do
  [ "$a" = 4 ] && continue
  has_event "$work/run2/events.csv" agent_lost 4 "by agent $a" ||
    fail "agent $a did not report agent 4 lost (events.csv)"
done
echo "ok   the watcher rebuilt, and the fault fired and was detected by every survivor"
unset SKEIN_TEST_REBUILD
check_no_processes "$domain"
echo "rebuild ($mode): participants rebuilt at the start, the swarm flew on"
