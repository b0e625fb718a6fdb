#!/usr/bin/env bash
# Process test: past Fast DDS's 100-participants-per-host ceiling (docs/distributed.md#port-plan).
# N processes (N > 100), each an agent's participant with an agent's endpoints (skein
# discovery-bench's probes), on one host and one domain, with the port plan's fixed participant
# ids: every probe discovers every other (simple discovery). With Fast DDS's automatic ids,
# 110 probes matched at most about a quarter of the others in 240 s (measured, not run here:
# it takes the whole timeout). Then no process of the domain is left.
# Usage: many_participants.sh SKEIN DOMAIN N
skein=$1 domain=$2 n=$3
. "$(dirname "$0")/common.sh"
[ "$n" -gt 100 ] || fail "N must be above 100 to test the ceiling, got $n"

"$skein" discovery-bench --agents "$n" --domain "$domain" --timeout 400 --idle-s 1 \
  > "$work/fixed.log" 2>&1
rc=$?
fail_log=$work/fixed.log
[ $rc -eq 0 ] || fail "with fixed participant ids not all $n probes discovered each other (exit $rc)"
grep -q "$n agents (simple discovery, fixed participant ids): all discovered after" "$work/fixed.log" ||
  fail "no 'all discovered' line"
check_no_processes "$domain"
echo "many_participants: $(grep -h 'discovery-bench:' "$work/fixed.log" | sed 's/^discovery-bench: *//')"
