#!/usr/bin/env bash
# Process test: a hostile participant on the swarm's domain (`skein inject --forge 3`) copies
# agent 3's samples as they come, its incarnation and scenario hash included, and publishes them
# from its own participant: as the next tick with x + 400 m, three as two ticks ahead, one as
# agent 3's last sample (the forgeries of issue 15). Every process's receive gate must reject
# them as foreign_writer (counted in summary.json, per process), nobody may ask to rejoin, the
# supervisor's record must be complete, and the flight must equal `skein sim`'s (lockstep) or take
# its decisions (real time, MODE realtime RATE SPEEDUP).
# Usage: forged_states.sh SKEIN SCENARIO DOMAIN lockstep|realtime [RATE SPEEDUP] [--set k=v ...]
skein=$1 scenario=$2 domain=$3 mode=$4
shift 4
rt_args=()
if [ "$mode" = realtime ]; then
  rate=$1 speedup=$2
  shift 2
  rt_args=(--mode realtime --rate "$rate" --speedup "$speedup")
  dt=$(awk "BEGIN { printf \"%.17g\", 1 / $rate }")
  set -- "$@" --set "time.dt_s=$dt"
fi
. "$(dirname "$0")/common.sh"
run_pid=""
on_exit() { [ -n "$run_pid" ] && kill "$run_pid" 2> /dev/null; wait 2> /dev/null; }

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || fail "skein sim failed"
run_beside_injector "--forge 3" "${rt_args[@]}" "$@"
[ $inject_rc -eq 0 ] || fail "skein inject --forge failed"
[ $rc -eq 0 ] || { show_log "$work/run.log" 40; fail "skein run exited $rc"; }
# The forger did send all three kinds.
grep -qE "forged agent 3: [1-9][0-9]* samples one tick on and 400 m off, [1-9][0-9]* two ticks ahead, 1 last" \
  "$work/inject.log" || fail "the forger did not send every kind"
forger_ran_to_the_end "$work/inject.log" "$work/run/states.csv" 3
grep -q "rejected agent_state (foreign_writer" "$work/run.log" || fail "no foreign_writer rejection logged"
! grep -q "asking to rejoin" "$work/run.log" || { grep "asking to rejoin" "$work/run.log"; fail "an agent was made to believe it was dropped"; }
! grep -q "rejected agent_state (tick_backwards" "$work/run.log" || fail "a forgery advanced a tick log (tick_backwards after it)"
grep -q '"complete": true' "$work/run/summary.json" || fail "the supervisor's record is not complete"
# Every reader of agent states counted foreign_writer rejects (summary.json, per process).
every_process_counted foreign_writer "$work/run/summary.json" ||
  fail "summary.json rejects: not every process counted the forgeries"
echo "ok   every process rejected the forgeries (foreign_writer)"
if [ "$mode" = realtime ]; then
  "$skein" compare --decisions "$work/sim" "$work/run" > "$work/cmp.txt" ||
    { cat "$work/cmp.txt"; fail "real time took other decisions than skein sim"; }
else
  "$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" ||
    { cat "$work/cmp.txt"; fail "the flight changed"; }
fi
check_no_processes "$domain"
echo "forged_states: $mode: every forgery rejected, the flight is skein sim's"
