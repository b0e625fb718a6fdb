#!/usr/bin/env bash
# Process test: `skein run --hosts` (docs/distributed.md#hosts-of-their-own---hosts). Skipped
# (exit 77, saying why) on a machine that cannot make what it needs: not root, no iproute2 or
# iptables, or no namespace, bridge, veth or statistic match.
# 1. Lockstep with every process on a host of its own (a network namespace each, on one bridge,
#    the network profile, not loopback) equals `skein sim` bit for bit, and the processes really
#    ran in namespaces of their own (read from /proc while they fly).
# 2. Ctrl-C (SIGINT to the launcher) in the middle of a per-role run: exit 130, nothing left.
# 3. A launcher killed (SIGKILL) leaves its network: a new run on that domain is refused with a
#    message naming `skein net clean`, which removes it; then nothing is left.
# After each: no namespace, veth or bridge of the domain remains (ip netns, /sys/class/net).
# Usage: hosts.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"
pid=""
on_exit() {
  if [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null; then kill -KILL "$pid"; wait "$pid"; fi
  "$skein" net clean --domain "$domain" > /dev/null 2>&1 || true
}

if [ "$(id -u)" -ne 0 ]; then echo "SKIP: --hosts needs root (network namespaces)"; exit 77; fi
command -v ip > /dev/null || { echo "SKIP: no ip command (Debian package iproute2)"; exit 77; }
# What the test needs of the machine, tried once: a namespace, a bridge, a veth into the
# namespace, and iptables' statistic match inside it. A machine that cannot is skipped, saying
# which; everything after this is Skein's to get right.
probe="skein-probe-$$" pbr="skpb$$" pveth="skpv$$"
probe_cleanup() {
  ip link del "$pbr" 2> /dev/null
  ip link del "$pveth" 2> /dev/null
  ip netns del "$probe" 2> /dev/null
  true
}
try() { "$@" 2>> "$work/probe.err" || { probe_cleanup; echo "SKIP: this machine cannot: $* ($(tail -n 1 "$work/probe.err"))"; exit 77; }; }
try ip netns add "$probe"
try ip link add "$pbr" type bridge
try ip link add "$pveth" type veth peer name eth0 netns "$probe"
try ip link set "$pveth" master "$pbr"
command -v iptables > /dev/null || { probe_cleanup; echo "SKIP: no iptables (Debian package iptables)"; exit 77; }
try ip netns exec "$probe" iptables -w -A INPUT -m statistic --mode random --probability 0.5 -j DROP
probe_cleanup

# wait_for_tick LOG K: until the supervisor's status in LOG passes tick K (bounded: 120 s).
wait_for_tick() {
  local k=""
  for _ in $(seq 1 1200); do
    k=$(sed -n 's/^supervisor: tick \([0-9]*\) .*/\1/p' "$1" | tail -n 1)
    [ -n "$k" ] && [ "$k" -ge "$2" ] && return 0
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  tail -n 20 "$1"
  fail "the flight never reached tick $2"
}

# start_run OUT LOG ARGS...: `skein run $scenario --out OUT … ARGS` in the background (its PID in
# $pid), 60 s of flight: long enough to be interrupted.
start_run() {
  local out=$1 log=$2
  shift 2
  "$skein" run "$scenario" --out "$out" --no-plots --domain "$domain" --set time.duration_s=60 \
    "$@" > "$log" 2>&1 &
  pid=$!
}

check_no_hosts_left "$domain" "before the test"

# 1. Per process, lockstep: bit for bit the simulator's flight.
"$skein" sim "$scenario" --out "$work/sim" --no-plots --set time.duration_s=30 > "$work/sim.log" ||
  { cat "$work/sim.log"; fail "skein sim failed"; }
"$skein" run "$scenario" --hosts per-process --out "$work/run" --no-plots --domain "$domain" \
  --stall-timeout 10 --set time.duration_s=30 > "$work/run.log" 2>&1 &
pid=$!
# While it flies: the namespaces of its processes (the launcher stays in the machine's own).
wait_for_tick "$work/run.log" 100
namespaces=$(for p in $(pgrep -f -- "--domain $domain( |$)"); do readlink "/proc/$p/ns/net"; done |
  sort -u | wc -l)
wait "$pid"
rc=$?
pid=""
show_log "$work/run.log" 12
[ $rc -eq 0 ] || fail "skein run --hosts per-process exited $rc"
grep -q "skein run: 7 hosts in network namespaces" "$work/run.log" ||
  fail "the launcher did not say it made 7 hosts"
echo "network namespaces seen while flying: $namespaces (7 hosts and the launcher's own)"
[ "$namespaces" -eq 8 ] || fail "expected 8 network namespaces (7 hosts and the launcher's), saw $namespaces"
"$skein" compare "$work/sim" "$work/run" || fail "states.csv across 7 hosts differs from skein sim"
cmp -s "$work/sim/events.csv" "$work/run/events.csv" ||
  { diff "$work/sim/events.csv" "$work/run/events.csv" | head; fail "events.csv differs"; }
check_no_processes "$domain"
check_no_hosts_left "$domain" "after the per-process run"

# 1b. The link model in the hosts' kernels (--link-layer kernel): 5 % of what each agent's host
#     receives is dropped by iptables; reliable QoS repairs it, so lockstep still equals skein
#     sim without a link. A link the kernel cannot make (a delay: no netem) is refused first.
"$skein" run "$scenario" --hosts per-process --link-layer kernel --link delay_s=0.1 \
  --out "$work/refused" --no-plots --domain "$domain" > "$work/refused.log" 2>&1
rc=$?
cat "$work/refused.log"
[ $rc -eq 2 ] || fail "a delay at the kernel layer was not refused (exit $rc, expected 2)"
grep -q "delay_s/jitter_s" "$work/refused.log" || fail "the refusal does not name the delay"
check_no_hosts_left "$domain" "after the refused run"
"$skein" sim "$scenario" --out "$work/sim3" --no-plots --set time.duration_s=3 > "$work/sim3.log" ||
  fail "skein sim (3 s) failed"
"$skein" run "$scenario" --hosts per-process --link-layer kernel --link loss=0.05,seed=3 \
  --out "$work/kernel" --no-plots --domain "$domain" --stall-timeout 20 \
  --set time.duration_s=3 > "$work/kernel.log" 2>&1
rc=$?
show_log "$work/kernel.log" 4
[ $rc -eq 0 ] || fail "skein run --link-layer kernel exited $rc"
grep -q "the link's 5 % loss in every agent host's kernel" "$work/kernel.log" ||
  fail "the launcher did not say it put the loss in the agents' kernels"
"$skein" compare "$work/sim3" "$work/kernel" || fail "lockstep over kernel-level loss differs from skein sim"
# The kernel's counters, read before the hosts went: every agent host dropped some of what it
# received, near the 5 % asked for (thousands of datagrams each: 1-15 % is far outside chance),
# and the other hosts are not listed (their kernels drop nothing).
[ -f "$work/kernel/network.json" ] || fail "no network.json in the run folder"
python3 - "$work/kernel/network.json" <<'EOF' || fail "network.json: the kernel's counters are off"
import json, sys
j = json.load(open(sys.argv[1]))
hosts = {h["host"]: h for h in j["hosts"]}
assert sorted(hosts) == ["agent-%d" % i for i in range(1, 6)], sorted(hosts)
for name, h in hosts.items():
    assert h["received"] > 1000, (name, h)
    frac = h["loss_dropped"] / h["received"]
    assert 0.01 < frac < 0.15, (name, frac)
d = j["agent_receive_delivery"]
assert 0.85 < d < 0.99, d
print("ok   network.json: the agents' hosts kept %.3f of %d datagrams" %
      (d, sum(h["received"] for h in hosts.values())))
EOF
check_no_processes "$domain"
check_no_hosts_left "$domain" "after the kernel-layer run"

# 2. Per role, interrupted.
start_run "$work/int" "$work/int.log" --hosts per-role
wait_for_tick "$work/int.log" 300
grep -q "skein run: 3 hosts in network namespaces" "$work/int.log" ||
  fail "the per-role run did not make 3 hosts"
kill -INT "$pid"
wait "$pid"
rc=$?
pid=""
[ $rc -eq 130 ] || fail "skein run --hosts exited $rc after SIGINT, expected 130"
check_no_processes "$domain"
check_no_hosts_left "$domain" "after Ctrl-C"

# 3. The launcher killed: its network stays (its children die with it), is refused, and cleaned.
start_run "$work/kill" "$work/kill.log" --hosts per-role
wait_for_tick "$work/kill.log" 100
kill -KILL "$pid"
wait "$pid"
pid=""
for _ in $(seq 1 100); do
  pgrep -f -- "--domain $domain( |$)" > /dev/null || break
  sleep 0.1
done
check_no_processes "$domain"
[ -n "$(hosts_left "$domain")" ] || fail "a killed launcher left nothing: the next check would prove nothing"
"$skein" run "$scenario" --hosts per-role --out "$work/again" --no-plots --domain "$domain" \
  > "$work/again.log" 2>&1
rc=$?
cat "$work/again.log"
[ $rc -eq 2 ] || fail "a run on a domain whose network was left behind exited $rc, expected 2"
grep -q "skein net clean --domain $domain" "$work/again.log" ||
  fail "the refusal does not name skein net clean"
[ ! -e "$work/again" ] || fail "the refused run wrote a run folder"
"$skein" net clean --domain "$domain" | tee "$work/clean.log"
grep -q "removed namespace skein-d$domain-agents" "$work/clean.log" ||
  fail "skein net clean did not remove the agents' namespace"
check_no_hosts_left "$domain" "after skein net clean"
"$skein" net clean --domain "$domain" | grep -q "nothing of Skein's network to remove" ||
  fail "a second skein net clean found something"
echo "hosts: lockstep across 7 namespaces equals skein sim; Ctrl-C and skein net clean leave nothing"
