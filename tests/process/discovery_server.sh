#!/usr/bin/env bash
# Process test: discovery through a Fast DDS Discovery Server (`--discovery server[=IP:PORT]`,
# docs/network.md#discovery), on DDS domain DOMAIN (59: its own).
# 1. `skein run --loopback --discovery server`: the launcher's own server; lockstep equals
#    `skein sim`, every process was its client, and the server's port is free afterwards.
# 2. Clients of a server that is not there find nobody, although simple discovery on the same
#    host would find them: discovery really goes through the server, never around it.
# 3. `--discovery server=IP:PORT` with Fast DDS's own `fast-discovery-server` (fastdds-tools),
#    started and ended here by its PID: equals `skein sim` too. Skipped, saying why, without it.
# 4. Ctrl-C of a run with the launcher's server: exit 130, no process left, the port free.
# 5. `--hosts per-process --discovery server` (the server on the launcher's own host, on the
#    bridge): equals `skein sim`; no namespace left. Skipped, saying why, where the machine
#    cannot make namespaces (as hosts.sh).
# Usage: discovery_server.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
shm_before=$(ls /dev/shm 2> /dev/null | sort)
. "$(dirname "$0")/common.sh"
pid="" fds_pid=""
on_exit() {
  local p
  for p in $pid $fds_pid; do
    if kill -0 "$p" 2> /dev/null; then kill -KILL "$p"; wait "$p"; fi
  done
  if [ "$(id -u)" -eq 0 ]; then "$skein" net clean --domain "$domain" > /dev/null 2>&1 || true; fi
}
port=$((7405 + 250 * domain))      # the launcher's server (transport::default_server_port)
user_port=$((7406 + 250 * domain))  # a server of the user's (part 3), and its data port
absent_port=$((7408 + 250 * domain))
port_free() { ! ss -Huln 2> /dev/null | awk '{ print $4 }' | grep -Eq ":$1\$"; }
# served LOG: how many participants the launcher's server says it served.
served() { sed -n 's/^skein run: the Discovery Server at .* served \([0-9]*\) participants$/\1/p' "$1"; }
# wait_for LOG PATTERN WHAT: until a line of LOG matches (bounded: 60 s, or the process $pid ends).
wait_for() {
  for _ in $(seq 1 600); do
    grep -Eq "$2" "$1" && return 0
    [ -z "$pid" ] || kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  tail -n 20 "$1"
  fail "never saw $3"
}
port_free "$port" || fail "port $port (domain $domain's server) is taken before the test"

"$skein" sim "$scenario" --out "$work/sim" --no-plots --set time.duration_s=30 > "$work/sim.log" ||
  { cat "$work/sim.log"; fail "skein sim failed"; }
equals_sim() {  # equals_sim RUN_FOLDER WHAT
  "$skein" compare "$work/sim" "$1" > "$work/compare.log" ||
    { cat "$work/compare.log"; fail "$2: states.csv differs from skein sim"; }
  cmp -s "$work/sim/events.csv" "$1/events.csv" || fail "$2: events.csv differs from skein sim"
  echo "ok: $2 equals skein sim"
}

# fly_through_launchers_server NAME WHERE WHAT ARGS...: lockstep `skein run` into $work/NAME
# with the launcher's own Discovery Server (and ARGS): it exits 0, says it ran the server at
# WHERE (an ERE), served all 7 processes, and the run equals skein sim; nothing of the domain
# is left running.
fly_through_launchers_server() {
  local name=$1 where=$2 what=$3 n
  shift 3
  run_skein_with_retry "$work/$name.log" "$scenario" --out "$work/$name" --no-plots \
    --domain "$domain" --discovery server --stall-timeout 10 --set time.duration_s=30 "$@"
  [ $rc -eq 0 ] || fail "$what: skein run --discovery server exited $rc"
  grep -Eq "Discovery Server at $where" "$work/$name.log" ||
    fail "$what: the launcher did not say it ran the server at $where"
  n=$(served "$work/$name.log")
  [ -n "$n" ] && [ "$n" -ge 7 ] || fail "$what: the server served ${n:-no} participants, not 7"
  equals_sim "$work/$name" "$what"
  check_no_processes "$domain"
}

# 1. The launcher's server, on loopback.
fly_through_launchers_server run1 "127\.0\.0\.1:$port \(the launcher's\)" \
  "lockstep through the launcher's Discovery Server" --loopback
port_free "$port" || fail "the server's port $port is still bound after the run"

# 2. Two agents, clients of a server that is not there: each finds only itself. (With simple
#    discovery the same two find each other: "2 of 5".)
pids=()
for id in 1 2; do
  "$skein" agent --id "$id" --scenario "$scenario" --loopback --domain "$domain" --no-supervisor \
    --discovery "server=127.0.0.1:$absent_port" --startup-timeout 3 > "$work/absent$id.log" 2>&1 &
  pids+=($!)
done
reap_roles
for i in 0 1; do
  [ "${codes[$i]}" -ne 0 ] || fail "agent $((i + 1)) started without a server"
  grep -q "discovery timed out after 3 s: 1 of 5 agent-state writers" "$work/absent$((i + 1)).log" ||
    fail "agent $((i + 1)) found a peer without the server: discovery went around it"
done
echo "ok: clients of an absent server find nobody"

# 3. The user's server: Fast DDS's fast-discovery-server, on 127.0.0.1 only (an XML profile: UDP
#    on loopback, its ports in domain $domain's gap, server id 0's GUID prefix).
if ! command -v fast-discovery-server > /dev/null; then
  echo "SKIP part 3: no fast-discovery-server (Debian package fastdds-tools)"
else
  cat > "$work/server.xml" << EOF
<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="test_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address><port>$((user_port + 1))</port></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>$user_port</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <userTransports><transport_id>udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
EOF
  fast-discovery-server -x "test_server@$work/server.xml" > "$work/fds.log" 2>&1 &
  fds_pid=$!
  pid=$fds_pid
  wait_for "$work/fds.log" "Server is running" "fast-discovery-server running"
  pid=""
  run_skein_with_retry "$work/run3.log" "$scenario" --out "$work/run3" --no-plots --loopback \
    --domain "$domain" --discovery "server=127.0.0.1:$user_port" --stall-timeout 10 \
    --set time.duration_s=30
  [ $rc -eq 0 ] || fail "skein run --discovery server=127.0.0.1:$user_port exited $rc"
  grep -q "Discovery Server at 127.0.0.1:$user_port (yours)" "$work/run3.log" ||
    fail "the launcher did not say it used the user's server"
  equals_sim "$work/run3" "lockstep through fast-discovery-server"
  kill -INT "$fds_pid"
  wait "$fds_pid"
  fds_rc=$?
  fds_pid=""
  [ $fds_rc -eq 0 ] || fail "fast-discovery-server exited $fds_rc on SIGINT"
  check_no_processes "$domain"
fi

# 4. Ctrl-C of a run with the launcher's server.
"$skein" run "$scenario" --out "$work/run4" --no-plots --loopback --domain "$domain" \
  --discovery server --set time.duration_s=300 > "$work/run4.log" 2>&1 &
pid=$!
wait_for "$work/run4.log" "^supervisor: tick [1-9][0-9]{2}" "the flight pass tick 100"
kill -INT "$pid"
wait "$pid"
rc=$?
pid=""
[ $rc -eq 130 ] || { tail -n 20 "$work/run4.log"; fail "Ctrl-C: exit $rc, expected 130"; }
check_no_processes "$domain"
port_free "$port" || fail "Ctrl-C: the server's port $port is still bound"
echo "ok: Ctrl-C ends the run and its server"

# 5. Across hosts: every process in a namespace of its own, the server on the launcher's host.
skip_hosts=""
if [ "$(id -u)" -ne 0 ]; then
  skip_hosts="not root (network namespaces)"
elif ! command -v ip > /dev/null; then
  skip_hosts="no ip command (Debian package iproute2)"
else
  probe="skein-probe-$$" pbr="skpb$$" pveth="skpv$$"
  if ! { ip netns add "$probe" && ip link add "$pbr" type bridge &&
         ip link add "$pveth" type veth peer name eth0 netns "$probe"; } 2> "$work/probe.err"; then
    skip_hosts="this machine cannot make a namespace, bridge and veth ($(tail -n 1 "$work/probe.err"))"
  fi
  ip link del "$pbr" 2> /dev/null
  ip link del "$pveth" 2> /dev/null
  ip netns del "$probe" 2> /dev/null
fi
if [ -n "$skip_hosts" ]; then
  echo "SKIP part 5 (--hosts per-process): $skip_hosts"
else
  fly_through_launchers_server run5 \
    "10\.77\.$((2 * domain))\.[0-9]+:$port \(the launcher's, on host launcher\)" \
    "lockstep across 8 namespaces through the Discovery Server" --hosts per-process
  check_no_hosts_left "$domain" "--hosts"
fi

new=$(shm_left "$shm_before" | grep -E '^(fastrtps|fastdds|sem\.fastrtps)_')
[ -z "$new" ] || echo "note: Fast DDS files in /dev/shm that no process holds appeared during the test (other tests may run in parallel): $(echo $new | wc -w)"
echo "discovery_server: every check passed"
