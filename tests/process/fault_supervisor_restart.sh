#!/usr/bin/env bash
# Process test: the supervisor SIGKILLed at KILL s and started again (--resume) at RESTART s, in
# lockstep. The agents fly on unaffected; the run folder names the missing interval (summary.json
# "missing", a supervisor_gap event) and everything outside it equals `skein sim` row for row;
# the journal is gone once the folder is written.
# Usage: fault_supervisor_restart.sh SKEIN SCENARIO DOMAIN KILL RESTART [--set k=v ...]
skein=$1 scenario=$2 domain=$3 kill_at=$4 restart_at=$5
shift 5
. "$(dirname "$0")/common.sh"

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || fail "skein sim failed (exit $?)"
fly_with_faults 10 "kill:supervisor@${kill_at}s,restart:supervisor@${restart_at}s" "$@"
grep -q "^FAULT restart:supervisor@.*started again" "$work/run.log" || fail "the supervisor was not restarted"
grep -q "^supervisor: resumed from" "$work/run.log" || fail "the new supervisor did not resume from the journal"
[ ! -e "$work/run.journal" ] || fail "the journal was left behind"

s="$work/run/summary.json"
[ "$(grep -c '"first_tick"' "$s")" = "1" ] || fail "summary.json does not name exactly one missing interval"
grep -q '"complete": false' "$s" || fail "summary.json does not say the record is incomplete"
first=$(sed -n 's/.*"first_tick": \([0-9]*\).*/\1/p' "$s")
last=$(sed -n 's/.*"last_tick": \([0-9]*\).*/\1/p' "$s")
kill_tick=$(sed -n 's/^FAULT kill:supervisor@.* at tick \([0-9]*\).*/\1/p' "$work/run.log")
restart_tick=$(sed -n 's/^FAULT restart:supervisor@.* at tick \([0-9]*\).*/\1/p' "$work/run.log" | head -1)
echo "missing ticks $first..$last; killed at tick $kill_tick, restarted at tick $restart_tick"
[ "$first" -le "$kill_tick" ] || fail "ticks before the kill are missing from the record"
[ "$last" -ge "$restart_tick" ] || fail "the interval ends before the restart: a silent hole"
grep -q ",supervisor_gap,.*ticks $first\.\.$last " "$work/run/events.csv" ||
  fail "events.csv has no supervisor_gap event for ticks $first..$last"
"$skein" compare "$work/sim" "$work/run" --skip-missing || fail "outside the missing interval the record differs from skein sim"
check_no_processes "$domain"
echo "fault_supervisor_restart: ticks $first..$last named missing, everything else equal to skein sim"
