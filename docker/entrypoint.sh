#!/usr/bin/env bash
# The entry point of the Skein image: one role of the swarm per container, configured from the
# environment, then exec'd so that the role is the container's main process and gets its
# signals directly (docker stop = SIGTERM to skein itself, no wrapper in between).
#
#   entrypoint.sh agent | radar | supervisor | run | sim | <any skein subcommand> [extra args]
#   entrypoint.sh health      exit 0 while a skein process runs in this container (healthcheck)
#
# Environment (all optional except where said); skein itself reads the SKEIN_* options
# (docs/distributed.md):
#   SKEIN_SCENARIO   scenario file inside the container (default /opt/skein/scenarios/paper_split.yaml)
#   SKEIN_DOMAIN     DDS domain id, 0..101 (default 0)
#   SKEIN_AGENT_ID   agent: its id, 1..N; if unset, taken from the container's hostname or name
#                    ending in -N or _N: podman-compose names replica N of service agent
#                    <project>_agent_N, and podman writes that name into /etc/hosts beside
#                    the hostname (docker's /etc/hosts holds only the hostname: set the id)
#   SKEIN_MODE       lockstep | realtime (default lockstep)
#   SKEIN_RATE       step rate [Hz] (default: the scenario's dt)
#   SKEIN_SPEEDUP    real time: speed-up factor (default 1)
#   SKEIN_OUT        supervisor / run: the run folder (default /runs/<hostname>)
#   SKEIN_SET        scenario overrides, separated by ';' (e.g. "time.duration_s=60;obstacles.0.radius_m=35")
#   SKEIN_LOOPBACK   1: loopback-only transport (tests on one host)
#   SKEIN_BIN        the skein binary (default: skein on PATH, else /opt/skein/build/release/bin/skein)
#   SKEIN_PLOTS      supervisor / run: 0 for no plots; without gnuplot in the image (the runtime
#                    image has none, docs/containers.md) the plots are left out, with a note
set -euo pipefail

bin="${SKEIN_BIN:-$(command -v skein || echo /opt/skein/build/release/bin/skein)}"
scenario="${SKEIN_SCENARIO:-/opt/skein/scenarios/paper_split.yaml}"
die() {
  echo "skein entrypoint: $*" >&2
  exit 2
}

[[ $# -ge 1 ]] || die "usage: entrypoint.sh agent|radar|supervisor|run|<skein subcommand> [args]"
role="$1"
shift
if [[ "${role}" == health ]]; then
  for comm in /proc/[0-9]*/comm; do
    [[ "$(cat "${comm}" 2>/dev/null)" == skein ]] && exit 0
  done
  echo "skein entrypoint: no skein process runs in this container" >&2
  exit 1
fi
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
      # The hostname, then the other names of this host in /etc/hosts (podman: the container's
      # name, e.g. skein_agent_3).
      names=("${host}")
      if [[ -r /etc/hosts ]]; then
        read -r -a more < <(awk -v h="${host}" '{for (i = 2; i <= NF; i++) if ($i == h) {
          for (j = 2; j <= NF; j++) if ($j != h) printf "%s ", $j; exit}}' /etc/hosts) || true
        names+=("${more[@]}")
      fi
      for name in "${names[@]}"; do
        if [[ "${name}" =~ [-_]([0-9]+)$ ]]; then
          id="${BASH_REMATCH[1]}"
          break
        fi
      done
      [[ -n "${id}" ]] ||
        die "agent: set SKEIN_AGENT_ID, or name the container like agent-3 (names: ${names[*]})"
    fi
    [[ "${id}" =~ ^[0-9]+$ ]] || die "SKEIN_AGENT_ID=${id}: must be a positive integer"
    SKEIN_AGENT_ID="${id}" exec "${bin}" agent "$@"
    ;;
  supervisor | run)
    if [[ "${SKEIN_PLOTS:-1}" == 0 ]] || ! command -v gnuplot >/dev/null; then
      [[ "${SKEIN_PLOTS:-1}" == 0 ]] ||
        echo "skein entrypoint: no gnuplot in this image: the run folder gets no plots" >&2
      [[ " $* " == *" --no-plots "* ]] || set -- --no-plots "$@"
    fi
    SKEIN_OUT="${SKEIN_OUT:-/runs/${HOSTNAME:-$(hostname)}}" exec "${bin}" "${role}" --force "$@"
    ;;
  *)
    exec "${bin}" "${role}" "$@"
    ;;
esac
