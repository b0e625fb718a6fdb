#!/usr/bin/env bash
# Process test: `skein sweep` in its process engines. A two-point grid over a link model flown
# by lockstep processes gives the sim engine's figures exactly (lockstep with a link model equals
# skein sim bit for bit); one point in real time gives a row with no violation. A second call
# flies nothing again.
# Usage: sweep_engines.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"

grid=(--vary network.delay_s=0,0.05 --seeds 1 --set time.duration_s=30 --link loss=0.1 --no-plots)
"$skein" sweep "$scenario" "${grid[@]}" --out "$work/sim" >"$work/sim.log" 2>&1 ||
  fail "sweep --engine sim exited $? ($(tail -n 3 "$work/sim.log"))"
"$skein" sweep "$scenario" "${grid[@]}" --engine lockstep --domain "$domain" --out "$work/lock" \
  >"$work/lock.log" 2>&1 || fail "sweep --engine lockstep exited $? ($(tail -n 3 "$work/lock.log"))"
# The figures both engines compute alike: columns 3.. up to time_to_goal_s, and the shift.
figures() { csv_awk '{ print col("network.delay_s"), col("min_obstacle_m"), col("min_inter_agent_m"), col("violations"), col("max_slot_error_m"), col("decision_shift_s") }' "$1"; }
figures "$work/sim/sweep.csv" >"$work/sim.txt"
figures "$work/lock/sweep.csv" >"$work/lock.txt"
cat "$work/lock.txt"
[ "$(wc -l <"$work/lock.txt")" -eq 2 ] || fail "sweep.csv of the lockstep engine has no 2 rows"
diff "$work/sim.txt" "$work/lock.txt" || fail "the lockstep engine's figures differ from the sim engine's"
"$skein" sweep "$scenario" "${grid[@]}" --engine lockstep --domain "$domain" --out "$work/lock" \
  >"$work/again.log" 2>&1 || fail "the second lockstep sweep exited $?"
grep -q "2 done before" "$work/again.log" || { cat "$work/again.log"; fail "the second call flew again"; }
"$skein" sweep "$scenario" --vary network.delay_s=0.2 --seeds 1 --set time.duration_s=30 \
  --link loss=0.3 --no-plots --engine realtime --domain "$domain" --out "$work/rt" >"$work/rt.log" 2>&1 ||
  fail "sweep --engine realtime exited $? ($(tail -n 3 "$work/rt.log"))"
row=$(csv_awk '{ print col("violations"), col("state_age_p50_s"), col("false_losses") }' "$work/rt/sweep.csv")
echo "realtime: violations, state age p50 [s], false losses: $row"
set -- $row
[ "$1" = 0 ] || fail "the real-time run had violations"
[ -n "$2" ] || fail "the real-time row has no state age"
check_no_processes "$domain"
echo "sweep_engines: lockstep equals sim, real time flies"
