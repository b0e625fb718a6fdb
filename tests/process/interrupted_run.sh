#!/usr/bin/env bash
# Process test: Ctrl-C (SIGINT to the launcher) in the middle of a lockstep flight. Every child
# ends, skein run exits 130, and the run folder is written with what the supervisor logged,
# marked incomplete with the reason (complete false, all_reached_goal false, the missing ticks
# named); no journal is left; the same command again with --force flies the whole run.
# Usage: interrupted_run.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"
pid=""
on_exit() { if [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null; then kill -KILL "$pid"; fi; }

out="$work/run"
# Wait for the record to pass tick 300, then interrupt.
start_run_until_tick 300
kill -INT "$pid"
wait "$pid"
code=$?
pid=""
show_log "$work/run.log" 15
[ $code -eq 130 ] || fail "skein run exited $code after SIGINT, expected 130"
check_no_processes "$domain"
s="$out/summary.json"
[ -f "$s" ] || fail "no run folder after the interrupt"
grep -q '"complete": false' "$s" || fail "the interrupted record does not say it is incomplete"
grep -q '"all_reached_goal": false' "$s" || fail "the interrupted record claims every agent reached the goal"
grep -q '"why": "the supervisor was stopped by SIG' "$s" || fail "summary.json does not say why the record is incomplete"
grep -q ',record_incomplete,' "$out/events.csv" || fail "events.csv has no record_incomplete event"
[ -f "$out/processes.json" ] || fail "processes.json missing"
[ ! -e "$work/run.journal" ] || fail "the journal was left behind"
ls "$work" | grep -q partial && fail "a partial folder was left"

# The same command again: without --force it is refused (a folder is there), with --force it flies.
"$skein" run "$scenario" --out "$out" --domain "$domain" --loopback --no-plots \
  --set time.duration_s=3 > "$work/again.log" 2>&1
[ $? -eq 2 ] || fail "a rerun without --force was not refused"
run_skein_with_retry "$work/force.log" "$scenario" --out "$out" --force --domain "$domain" \
  --loopback --no-plots --set time.duration_s=3
[ $rc -eq 0 ] || fail "the rerun with --force exited $rc"
grep -q '"complete": true' "$s" || fail "the rerun's record is not complete"
check_no_processes "$domain"
echo "interrupted_run: exit 130, an incomplete run folder that says why, a rerun with --force flew"
