#!/usr/bin/env bash
# Process test: a supervisor that hears nobody (no agent on its domain) gives up after its stall
# timeout and writes a run folder that tells the truth: complete false, all_reached_goal false,
# the ticks it expected named missing with the reason, exit 1.
# Usage: supervisor_stall.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"

"$skein" supervisor --scenario "$scenario" --out "$work/run" --domain "$domain" --loopback \
  --no-plots --quiet --stall-timeout 1 --startup-timeout 1 > "$work/sup.log" 2>&1
code=$?
cat "$work/sup.log"
[ $code -eq 1 ] || fail "the supervisor exited $code, expected 1"
s="$work/run/summary.json"
[ -f "$s" ] || fail "no run folder"
grep -q '"complete": false' "$s" || fail "summary.json claims a complete record"
grep -q '"all_reached_goal": false' "$s" || fail "summary.json claims every agent reached the goal"
grep -q '"why": "nothing received for 1 s' "$s" || fail "summary.json does not say why"
last=$(sed -n 's/.*"last_tick": \([0-9]*\).*/\1/p' "$s")
[ "$last" -gt 0 ] || fail "the expected ticks are not named missing"
[ ! -e "$work/run.journal" ] || fail "the journal was left behind"
echo "supervisor_stall: exit 1, ticks 0..$last named missing, nothing claimed"
