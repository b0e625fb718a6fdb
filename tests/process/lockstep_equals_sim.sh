#!/usr/bin/env bash
# Process test: `skein run` (supervisor, radar and N agents as separate processes over Fast DDS,
# loopback only, on its own domain) in lockstep writes the same states.csv as `skein sim`,
# whatever the start order. Then: no process of ours is left, and a Fast DDS file left in
# /dev/shm that no process holds is noted. Usage: lockstep_equals_sim.sh SKEIN SCENARIO DOMAIN START_ORDER [--set k=v ...]
skein=$1 scenario=$2 domain=$3 order=$4
shift 4
shm_before=$(ls /dev/shm 2>/dev/null | sort)
. "$(dirname "$0")/common.sh"

"$skein" sim "$scenario" --out "$work/sim" --no-plots "$@" >"$work/sim.log" || [ $? -eq 3 ] ||
  { cat "$work/sim.log"; fail "skein sim failed"; }
# EXPECT_ADOPTED: the link must make members adopt their leaders' decisions, in skein sim and
# in the agent processes alike (else the test would not exercise adoption).
if [ -n "${EXPECT_ADOPTED:-}" ]; then
  grep -Eq ' [1-9][0-9]* decisions adopted' "$work/sim.log" ||
    { grep '^link' "$work/sim.log"; fail "skein sim adopted no decision over this link"; }
fi
run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots \
  --domain "$domain" --loopback --start-order "$order" --start-gap-ms 200 --stall-timeout 10 "$@"
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "skein run exited $rc"
"$skein" compare "$work/sim" "$work/run" || fail "states.csv of the distributed run differs from skein sim"
cmp -s "$work/sim/events.csv" "$work/run/events.csv" || { diff "$work/sim/events.csv" "$work/run/events.csv" | head; fail "events.csv differs"; }
if [ -n "${EXPECT_ADOPTED:-}" ]; then
  grep -Eq "consistency: [1-9][0-9]* leaders' decisions adopted" "$work/run.log" ||
    fail "no agent process adopted a leader's decision"
fi
check_no_processes "$domain"
new=$(shm_left "$shm_before" | grep -E '^(fastrtps|fastdds|sem\.fastrtps)_')
[ -z "$new" ] || echo "note: Fast DDS files in /dev/shm that no process holds appeared during the test (other tests may run in parallel): $(echo $new | wc -w)"
echo "lockstep_equals_sim: $scenario ($order) identical to skein sim"
