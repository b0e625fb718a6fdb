#!/usr/bin/env bash
# Process test of the container entry point (no Docker engine here: the script the image runs,
# run directly). Every role is started through docker/entrypoint.sh from environment variables,
# each as its own process, exactly as docker/compose.yaml starts them: the run folder equals
# skein sim's, each PID is the skein process itself (exec, no wrapper), and bad settings are
# refused with exit code 2 and a message naming the variable.
# Usage: docker_roles.sh SKEIN ENTRYPOINT SCENARIO DOMAIN
skein=$1 entry=$2 scenario=$3 domain=$4
. "$(dirname "$0")/common.sh"
pids=()
on_exit() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  wait 2> /dev/null
}

export SKEIN_BIN="$skein" SKEIN_SCENARIO="$scenario" SKEIN_DOMAIN="$domain" SKEIN_LOOPBACK=1
export SKEIN_SET="time.duration_s=20;time.dt_s=0.02"

# Refusals: exit 2 and the variable named.
check_refused() {
  local what=$1 pattern=$2
  shift 2
  local out code
  out=$(env "$@" 2>&1)
  code=$?
  [ $code -eq 2 ] || fail "$what: exit $code, expected 2 ($out)"
  echo "$out" | grep -q "$pattern" || fail "$what: message '$out' does not name $pattern"
  echo "ok   refused: $what"
}
check_refused "domain out of range" SKEIN_DOMAIN SKEIN_DOMAIN=300 "$entry" radar
check_refused "missing scenario" SKEIN_SCENARIO SKEIN_SCENARIO=/nonexistent.yaml "$entry" radar
check_refused "agent without id" SKEIN_AGENT_ID SKEIN_AGENT_ID= HOSTNAME=x "$entry" agent
check_refused "no role" usage "$entry"

"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet --set time.duration_s=20 \
  --set time.dt_s=0.02 || fail "skein sim failed"
SKEIN_OUT="$work/run" "$entry" supervisor --no-plots --quiet > "$work/supervisor.log" 2>&1 &
pids+=($!)
sup=$!
"$entry" radar > "$work/radar.log" 2>&1 &
pids+=($!)
for id in 1 2 3 4 5; do
  SKEIN_AGENT_ID=$id "$entry" agent > "$work/agent$id.log" 2>&1 &
  pids+=($!)
done
# exec: the PID we started is skein itself, with its role on the command line.
# (Polled for up to 5 s: bash needs a moment before its exec.)
bin=$(readlink -f "$skein")
for p in "${pids[@]}"; do
  for _ in $(seq 50); do
    [ "$(readlink "/proc/$p/exe" 2> /dev/null)" = "$bin" ] && break
    sleep 0.1
  done
  [ "$(readlink "/proc/$p/exe" 2> /dev/null)" = "$bin" ] ||
    fail "PID $p is not the skein role process: $(tr '\0' ' ' < /proc/$p/cmdline 2> /dev/null)"
done
echo "ok   every PID is the skein process itself"
reap_roles
[ "${codes[*]}" = "0 0 0 0 0 0 0" ] || fail "exit codes (supervisor radar agents 1-5): ${codes[*]}"
"$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" || { cat "$work/cmp.txt"; fail "the containers' run differs from skein sim"; }
# The roles took their domain from the environment, not the command line.
for e in /proc/[0-9]*/environ; do
  [ "$(readlink "${e%/environ}/exe" 2> /dev/null)" = "$bin" ] &&
    tr '\0' '\n' < "$e" 2> /dev/null | grep -qx "SKEIN_DOMAIN=$domain" &&
    fail "a skein process of domain $domain is still running: ${e%/environ}"
done
echo "docker_roles: every role through docker/entrypoint.sh, the run equals skein sim"
