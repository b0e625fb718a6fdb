#!/usr/bin/env bash
# Process test of the swarm in real containers (podman, as root): the README's container section,
# walked command by command. It reads the commands between the README's two "containers:" markers
# and runs them, changed only where a test must differ from a user (names of its own, the binary
# already built, its domain and work folder):
#   ./skein image        -> ./skein image --binary SKEIN --tag localhost/skein-test-dDOMAIN
#   -p skein, skein_     -> -p skt<DOMAIN>, skt<DOMAIN>_
# and the environment SKEIN_DOMAIN, SKEIN_IMAGE, SKEIN_RUNS. Three flights, 7 containers each (the
# supervisor, the radar, 5 agents) on a podman network:
#   1. lockstep, the first 50 s (the split and both exits): the run folder equals skein sim's
#      (bit for bit);
#   2. real time at 50 Hz x5, the first 60 s (through the avoidance): 0 violations;
#   3. lockstep with `podman kill` of agent 4's container at t >= 30 s, the goal at 1500 m as in
#      the fault tests: the fault matrix's kill outcome (check_kill_outcome: every survivor reports it lost, its rows end, the survivors
#      reach the goal), and 0 violations;
#   4. with DDS Security: the same commands with docker/compose.secure.yaml on top and a PKI of
#      `skein pki init` (SKEIN_PKI), 20 s of lockstep: every container runs with SKEIN_SECURE and
#      the PKI mounted, and the run folder equals skein sim's. A start that Fast DDS 2.9.1's race
#      stalls rebuilds its participant (docs/known-problems.md#secure-discovery-stalls).
# After each flight, and on any exit, nothing of the test's is left: containers, networks,
# volumes, the test's image; a check proves it. The base image localhost/debian:12 is a cache and
# is kept. Skipped (exit 77), saying why, only where podman cannot run a container.
# Usage: containers.sh SKEIN ROOT DOMAIN
skein=$1 root=$2 domain=$3
. "$(dirname "$0")/common.sh"

proj="skt${domain}"
image="localhost/skein-test-d${domain}"
export CONTAINERS_CONF="$root/docker/containers.conf"
label="io.podman.compose.project=$proj"

# What the test made: every container and volume of its compose project, its network, its image.
leftovers() {
  podman ps -a --filter "label=$label" --format '{{.Names}}' 2> /dev/null | sed 's/^/container /'
  podman volume ls --filter "label=$label" --format '{{.Name}}' 2> /dev/null | sed 's/^/volume /'
  podman network exists "${proj}_swarm" 2> /dev/null && echo "network ${proj}_swarm"
  podman image exists "$image" 2> /dev/null && echo "image $image"
  true
}
remove_all() {
  local ids
  ids=$(podman ps -aq --filter "label=$label" 2> /dev/null)
  [ -n "$ids" ] && podman rm -f -v $ids > /dev/null 2>&1
  ids=$(podman volume ls -q --filter "label=$label" 2> /dev/null)
  [ -n "$ids" ] && podman volume rm -f $ids > /dev/null 2>&1
  podman network rm -f "${proj}_swarm" > /dev/null 2>&1
  true
}
on_exit() {
  remove_all
  podman rmi -f "$image" > /dev/null 2>&1
}

# --- can podman run here? ---
skip() {
  echo "SKIP: $*"
  exit 77
}
[ "$(id -u)" = 0 ] || skip "not root (podman runs as root here)"
for tool in podman podman-compose debootstrap runc; do
  command -v "$tool" > /dev/null || skip "$tool not installed (./skein installs it: docker/packages/host.txt)"
done
[ -z "$(leftovers)" ] || fail "left from an earlier run of this test (domain $domain): $(leftovers | tr '\n' ' ')"

# --- the README's commands ---
readme="$root/README.md"
sed -n '/^<!-- containers: the commands/,/^<!-- containers: end -->/p' "$readme" |
  sed -n '/^```sh$/,/^```$/p' | sed '1d;$d' | sed 's/[[:space:]]*#.*$//' | grep -v '^$' > "$work/readme.sh"
[ "$(wc -l < "$work/readme.sh")" -ge 5 ] || fail "no container commands found in $readme"
echo "the README's container commands:"
sed 's/^/  /' "$work/readme.sh"
sed -e "s|^\./skein image\$|./skein image --binary $skein --tag $image|" \
  -e "s/-p skein /-p $proj /g" -e "s/skein_/${proj}_/g" "$work/readme.sh" > "$work/steps.sh"
grep -q -- "--binary" "$work/steps.sh" || fail "the README has no line './skein image'"
grep -q "up -d" "$work/steps.sh" || fail "the README's commands start no compose project (up -d)"
grep -q "^podman wait " "$work/steps.sh" || fail "the README's commands wait for no container"

export SKEIN_DOMAIN="$domain" SKEIN_IMAGE="$image" SKEIN_RUNS="$work/runs"
mkdir -p "$work/runs"

# fly NAME [HOOK]: the README's steps in order in the repository root, the run folder
# $work/runs/NAME. The image is built only on the first flight. HOOK runs right after `up -d`.
# `podman wait` prints the supervisor's exit code: it is kept in $sup_code.
built=0
fly() {
  local name=$1 hook=${2:-} line out
  export SKEIN_RUN_NAME="$name"
  sup_code=""
  # (The steps come in on fd 3 and every command gets /dev/null as stdin: podman healthcheck
  # and podman-compose read stdin, and would eat the rest of the steps.)
  local steps=${fly_steps:-$work/steps.sh}
  while IFS= read -r line <&3; do
    case "$line" in
      "./skein image"*) [ $built = 1 ] && continue ;;
    esac
    echo "\$ $line"
    out=$(cd "$root" && eval "$line" 2>&1 < /dev/null)
    local rc=$?
    echo "$out" | grep -v "unable to get systemd connection to start healthchecks" | tail -n 3 | sed 's/^/  /'
    case "$line" in
      "./skein image"*) [ $rc = 0 ] || fail "the image failed (exit $rc)"; built=1 ;;
      *"up -d"*)
        [ $rc = 0 ] || fail "compose up failed (exit $rc)"
        [ -z "$hook" ] || $hook < /dev/null
        ;;
      "podman wait "*)
        [ $rc = 0 ] || fail "podman wait failed (exit $rc)"
        sup_code=$(echo "$out" | tail -n 1)
        podman logs "${proj}_supervisor_1" > "$work/$name.supervisor.log" 2>&1
        ;;
      *) [ $rc = 0 ] || fail "'$line' exited $rc" ;;
    esac
  done 3< "$steps"
  [ -z "$(leftovers | grep -v '^image ')" ] || fail "left after the README's commands: $(leftovers | tr '\n' ' ')"
  echo "ok   nothing left but the image after the README's last command"
  show_log "$work/$name.supervisor.log" 6
}

export_count() { csv_awk '{ print col("id") }' "$1/states.csv" | sort -un | wc -l; }
violations() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["overall"]["violations"])' "$1/summary.json"; }

# 1. Lockstep equals skein sim (the first 50 s: detection, decision, split and both exits).
unset SKEIN_MODE SKEIN_RATE SKEIN_SPEEDUP SKEIN_SET
"$skein" sim "$root/scenarios/paper_split.yaml" --out "$work/sim" --no-plots --quiet \
  --set time.duration_s=50 || fail "skein sim failed"
SKEIN_SET=time.duration_s=50 fly lockstep
[ "$sup_code" = 0 ] || fail "lockstep: the supervisor exited '$sup_code'"
"$skein" compare "$work/sim" "$work/runs/lockstep" > "$work/cmp.txt" ||
  { cat "$work/cmp.txt"; fail "lockstep in 7 containers differs from skein sim"; }
echo "ok   lockstep in 7 containers ($(export_count "$work/runs/lockstep") agents) equals skein sim"

# 2. Real time, 50 Hz x5: no violation.
# (60 s of the flight, through the avoidance: the suite's time is short.)
SKEIN_MODE=realtime SKEIN_RATE=50 SKEIN_SPEEDUP=5 SKEIN_SET=time.duration_s=60 fly realtime
[ "$sup_code" = 0 ] || fail "real time: the supervisor exited '$sup_code' (3: a violation)"
[ "$(violations "$work/runs/realtime")" = 0 ] || fail "real time: violations in summary.json"
grep -E "^timing" "$work/realtime.supervisor.log" || true
echo "ok   real time at 50 Hz x5 in 7 containers: 0 violations"

# 3. podman kill of agent 4's container at t >= 30 s of flight (the supervisor's status line);
# the goal at 1500 m, as in the fault tests, for a shorter flight.
kill_agent() {
  local i
  for i in $(seq 600); do
    podman logs "${proj}_supervisor_1" 2>&1 | grep -Eq "supervisor: tick [0-9]+ \(t=([3-9][0-9]|[1-9][0-9]{2,})\." &&
      break
    sleep 0.2
  done
  [ "$i" -lt 600 ] || fail "the flight never reached t = 30 s"
  # The compose healthcheck's command, run by hand (podman schedules healthchecks with systemd
  # timers, and this machine has no systemd): healthy while the role runs.
  podman healthcheck run "${proj}_agent_4" > /dev/null 2>&1 || fail "agent 4 is not healthy in flight"
  podman kill "${proj}_agent_4" > /dev/null || fail "podman kill ${proj}_agent_4 failed"
  podman healthcheck run "${proj}_agent_4" > /dev/null 2>&1 && fail "agent 4 still healthy after its kill"
  echo "  healthy in flight, unhealthy once killed; podman kill ${proj}_agent_4 ($(podman logs "${proj}_supervisor_1" 2>&1 | grep -o 'tick [0-9]* (t=[0-9.]* s)' | tail -n 1))"
}
SKEIN_SET="goal.position_m=[1500,0,0]" fly kill kill_agent
[ "$sup_code" = 0 ] || fail "kill: the supervisor exited '$sup_code'"
check_kill_outcome "$work/runs/kill" 4
[ "$(violations "$work/runs/kill")" = 0 ] || fail "kill: violations in summary.json"
echo "ok   podman kill of agent 4: the fault matrix's outcome, 0 violations"

# 4. DDS Security: the compose file for it on top, a PKI made here, 20 s of lockstep.
"$skein" pki init "$work/pki" --agents 5 > /dev/null || fail "skein pki init failed"
sed "s|-f docker/compose.yaml |-f docker/compose.yaml -f docker/compose.secure.yaml |" \
  "$work/steps.sh" > "$work/steps-secure.sh"
grep -q "compose.secure.yaml.*up -d" "$work/steps-secure.sh" || fail "no secure compose up in the steps"
"$skein" sim "$root/scenarios/paper_split.yaml" --out "$work/sim20" --no-plots --quiet \
  --set time.duration_s=20 || fail "skein sim failed"
# Every container of the project runs its role with --secure /pki (SKEIN_SECURE), the PKI mounted.
secure_env() {
  local c n=0
  for c in $(podman ps -a --filter "label=$label" --format '{{.Names}}'); do
    podman inspect --format '{{range .Config.Env}}{{println .}}{{end}}' "$c" | grep -qx "SKEIN_SECURE=/pki" ||
      fail "$c runs without SKEIN_SECURE=/pki"
    podman inspect --format '{{range .Mounts}}{{.Destination}} {{end}}' "$c" | grep -qw "/pki" ||
      fail "$c has no /pki mount"
    n=$((n + 1))
  done
  [ "$n" -eq 7 ] || fail "$n containers, not 7"
  echo "  7 containers, each with SKEIN_SECURE=/pki and the PKI mounted"
}
SKEIN_PKI="$work/pki" SKEIN_SET=time.duration_s=20 fly_steps="$work/steps-secure.sh" fly secure secure_env
[ "$sup_code" = 0 ] || fail "secure: the supervisor exited '$sup_code'"
"$skein" compare "$work/sim20" "$work/runs/secure" > "$work/cmp-secure.txt" ||
  { cat "$work/cmp-secure.txt"; fail "secure lockstep in 7 containers differs from skein sim"; }
echo "ok   lockstep with DDS Security in 7 containers equals skein sim"

on_exit
[ -z "$(leftovers)" ] || fail "left behind: $(leftovers | tr '\n' ' ')"
echo "containers: the README's commands; lockstep = skein sim, real time clean, a killed container handled, secure lockstep = skein sim; nothing left"
