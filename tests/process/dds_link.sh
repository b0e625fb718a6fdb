#!/usr/bin/env bash
# Process test: the link model at the DDS level (`--link-layer dds`, docs/network.md#three-layers).
# Every datagram an agent's participant receives (user data, discovery, heartbeats,
# acknowledgements, repairs) goes through the seeded model: here 5 % is lost. Reliable QoS
# repairs the losses, so lockstep still equals `skein sim` *without* a link, bit for bit, and
# every agent says how many datagrams its link dropped (more than none).
# Usage: dds_link.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"

"$skein" sim "$scenario" --out "$work/sim" --no-plots --set time.duration_s=3 > "$work/sim.log" ||
  { cat "$work/sim.log"; fail "skein sim failed"; }
run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots \
  --domain "$domain" --loopback --stall-timeout 20 --set time.duration_s=3 \
  --link-layer dds --link loss=0.05,seed=3
[ $rc -eq 0 ] || fail "skein run --link-layer dds exited $rc"
"$skein" compare "$work/sim" "$work/run" || fail "lockstep over the DDS-level link differs from skein sim"
cmp -s "$work/sim/events.csv" "$work/run/events.csv" || fail "events.csv differs"
for id in 1 2 3 4 5; do
  line=$(grep "^agent $id: dds link:" "$work/run.log") || fail "agent $id did not report its DDS-level link"
  echo "$line"
  dropped=$(echo "$line" | sed -n 's/.* \([0-9]*\) dropped.*/\1/p')
  [ -n "$dropped" ] && [ "$dropped" -gt 0 ] || fail "agent $id's DDS-level link dropped nothing"
done
check_no_processes "$domain"
echo "dds_link: 5 % of every datagram lost below DDS, repaired: lockstep equals skein sim"
