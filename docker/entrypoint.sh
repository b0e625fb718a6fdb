#!/usr/bin/env bash
# The entry point of the Skein image: one role of the swarm per container, configured from the
# environment, then exec'd so that the role is the container's main process and gets its
# signals directly (docker stop = SIGTERM to skein itself, no wrapper in between).
#
#   entrypoint.sh agent | radar | supervisor | run | sim | <any skein subcommand> [extra args]
#
# Environment (all optional except where said):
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

common=()
case "${role}" in
  agent | radar | supervisor | run)
    [[ -f "${scenario}" ]] || die "SKEIN_SCENARIO=${scenario}: no such file"
    if [[ "${role}" == run ]]; then
      common+=("${scenario}")
    else
      common+=(--scenario "${scenario}")
    fi
    domain="${SKEIN_DOMAIN:-0}"
    [[ "${domain}" =~ ^[0-9]+$ ]] && ((domain <= 101)) ||
      die "SKEIN_DOMAIN=${domain}: must be an integer in 0..101"
    common+=(--domain "${domain}" --mode "${SKEIN_MODE:-lockstep}")
    if [[ -n "${SKEIN_RATE:-}" ]]; then common+=(--rate "${SKEIN_RATE}"); fi
    if [[ -n "${SKEIN_SPEEDUP:-}" ]]; then common+=(--speedup "${SKEIN_SPEEDUP}"); fi
    if [[ "${SKEIN_LOOPBACK:-0}" == 1 ]]; then common+=(--loopback); fi
    if [[ -n "${SKEIN_SET:-}" ]]; then
      IFS=';' read -r -a sets <<<"${SKEIN_SET}"
      for s in "${sets[@]}"; do
        if [[ -n "${s}" ]]; then common+=(--set "${s}"); fi
      done
    fi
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
    exec "${bin}" agent "${common[@]}" --id "${id}" "$@"
    ;;
  radar)
    exec "${bin}" radar "${common[@]}" "$@"
    ;;
  supervisor | run)
    out="${SKEIN_OUT:-/runs/${HOSTNAME:-$(hostname)}}"
    exec "${bin}" "${role}" "${common[@]}" --out "${out}" --force "$@"
    ;;
  *)
    exec "${bin}" "${role}" "$@"
    ;;
esac
