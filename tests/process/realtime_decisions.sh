#!/usr/bin/env bash
# Process test: `skein run --mode realtime` (every role a process over Fast DDS, loopback only,
# its own domain) at RATE Hz and speed-up SPEEDUP takes the same decisions as `skein sim` at the
# same step (preserved, or split into the same groups with the same leaders and sides, each
# within 0.1 s of skein sim's decision time), with no violation, and summary.json carries the
# timing report (state age p50/p99, missed deadlines). With a link model in the arguments both
# engines fly it (skein sim per agent view, real time in the receive gates).
# Usage: realtime_decisions.sh SKEIN SCENARIO DOMAIN RATE SPEEDUP [--set k=v ...]
skein=$1 scenario=$2 domain=$3 rate=$4 speedup=$5
shift 5
. "$(dirname "$0")/common.sh"

dt=$(awk "BEGIN { printf \"%.17g\", 1 / $rate }")
"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet --set "time.dt_s=$dt" "$@" ||
  fail "skein sim failed (exit $?)"
run_skein_with_retry "$work/run.log" "$scenario" --mode realtime --rate "$rate" \
  --speedup "$speedup" --out "$work/run" --force --no-plots --domain "$domain" --loopback \
  --stall-timeout 10 "$@"
[ $rc -eq 0 ] || fail "skein run exited $rc (3: a violation)"
"$skein" compare --decisions "$work/sim" "$work/run" >"$work/decisions.txt"
rc=$?
cat "$work/decisions.txt"
[ $rc -eq 0 ] || fail "real time took other decisions than skein sim"
# Newest data may move a decision by a tick or two, never by more than 0.1 s (5 ticks at 50 Hz).
awk '/largest decision time difference/ { for (i = 1; i <= NF; ++i) if ($i == "difference") d = $(i + 1) }
     END { exit !(d != "" && d + 0 <= 0.1) }' "$work/decisions.txt" ||
  fail "a decision was taken more than 0.1 s away from skein sim's"
for key in '"timing"' '"state_age_ms"' '"p50"' '"p99"' '"missed_deadlines"' '"mode": "realtime"'; do
  grep -q "$key" "$work/run/summary.json" || fail "summary.json has no $key"
done
# With a link model (--link in the arguments) the delay shows in the state age: its p50 is at
# least EXPECT_STATE_AGE_P50_MIN_MS (the link's delay on the wall clock).
if [ -n "${EXPECT_STATE_AGE_P50_MIN_MS:-}" ]; then
  p50=$(awk '/"state_age_ms": \{/ { on = 1 } on && /"p50"/ { gsub(/[",]/, ""); print $2; exit }' \
    "$work/run/summary.json")
  echo "state age p50: $p50 ms (expected at least $EXPECT_STATE_AGE_P50_MIN_MS ms)"
  awk -v a="$p50" -v b="$EXPECT_STATE_AGE_P50_MIN_MS" 'BEGIN { exit !(a != "" && a + 0 >= b + 0) }' ||
    fail "the state age does not show the link's delay"
fi
grep -q '"decision_mismatches": 0' "$work/run/summary.json" ||
  echo "note: the agents' tables disagreed with a leader's decision for a while (see summary.json)"
check_no_processes "$domain"
echo "realtime_decisions: $scenario at $rate Hz x$speedup: same decisions as skein sim, no violation"
