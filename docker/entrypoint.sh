#!/usr/bin/env bash
# The entry point of the Skein image: one role of the swarm per container, configured from the
# environment, then exec'd so that the role is the container's main process and gets its
# signals directly (docker stop = SIGTERM to skein itself, no wrapper in between).
#
#   entrypoint.sh agent | radar | supervisor | run | sim | <any skein subcommand> [extra args]
#
# Environment (all optional except where said); skein itself reads the SKEIN_* options
# (docs/distributed.md):
#   SKEIN_SCENARIO   scenario file inside the container (default /opt/skein/scenarios/paper_split.yaml)
#   SKEIN_DOMAIN     DDS domain id, 0..101 (default 0)
#   SKEIN_AGENT_ID   agent: its id, 1..N; if unset, taken from a hostname ending in -N or _N
#                    (compose's agent-3, skein_agent_3)
#   SKEIN_MODE       lockstep | realtime (default lockstep)
#   SKEIN_RATE       step rate [Hz] (default: the scenario's dt)
#   SKEIN_SPEEDUP    real time: speed-up factor (default 1)
#   SKEIN_OUT        supervisor / run: the run folder (default /runs/<hostname>)
#   SKEIN_SET        scenario overrides, separated by ';' (e.g. "time.duration_s=60;obstacles.0.radius_m=35")
#   SKEIN_LOOPBACK   1: loopback-only transport (tests on one host)
#   SKEIN_BIN        the skein binary (default /opt/skein/build/release/bin/skein)
set -euo pipefail

bin="${SKEIN_BIN:-/opt/skein/build/release/bin/skein}"
scenario="${SKEIN_SCENARIO:-/opt/skein/scenarios/paper_split.yaml}"
die() {
  echo "skein entrypoint: $*" >&2
  exit 2
}

[[ $# -ge 1 ]] || die "usage: entrypoint.sh agent|radar|supervisor|run|<skein subcommand> [args]"
role="$1"
shift
[[ -x "${bin}" ]] || die "no skein binary at ${bin} (set SKEIN_BIN)"

case "${role}" in
  agent | radar | supervisor | run)
    # skein reads the shared options from the environment itself (SKEIN_DOMAIN, SKEIN_MODE, ...:
    # app/options.cpp), so nothing is translated here; only what is the container's own.
    export SKEIN_SCENARIO="${scenario}"
    [[ -f "${scenario}" ]] || die "SKEIN_SCENARIO=${scenario}: no such file"
    ;;
esac

case "${role}" in
  agent)
    id="${SKEIN_AGENT_ID:-}"
    if [[ -z "${id}" ]]; then
      host="${HOSTNAME:-$(hostname)}"
      [[ "${host}" =~ [-_]([0-9]+)$ ]] ||
        die "agent: set SKEIN_AGENT_ID, or name the container like agent-3 (hostname is ${host})"
      id="${BASH_REMATCH[1]}"
    fi
    [[ "${id}" =~ ^[0-9]+$ ]] || die "SKEIN_AGENT_ID=${id}: must be a positive integer"
    SKEIN_AGENT_ID="${id}" exec "${bin}" agent "$@"
    ;;
  supervisor | run)
    SKEIN_OUT="${SKEIN_OUT:-/runs/${HOSTNAME:-$(hostname)}}" exec "${bin}" "${role}" --force "$@"
    ;;
  *)
    exec "${bin}" "${role}" "$@"
    ;;
esac
