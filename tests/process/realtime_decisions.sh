#!/usr/bin/env bash
# Process test: `skein run --mode realtime` (every role a process over Fast DDS, loopback only,
# its own domain) at RATE Hz and speed-up SPEEDUP takes the same decisions as `skein sim` at the
# same step (preserved, or split into the same groups with the same leaders and sides, each
# within 0.1 s of skein sim's decision time), with no violation, and summary.json carries the
# timing report (state age p50/p99, missed deadlines).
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
grep -q '"decision_mismatches": 0' "$work/run/summary.json" ||
  echo "note: the agents' tables disagreed with a leader's decision for a while (see summary.json)"
check_no_processes "$domain"
echo "realtime_decisions: $scenario at $rate Hz x$speedup: same decisions as skein sim, no violation"
