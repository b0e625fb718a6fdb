# The swarm in containers: the supervisor, the radar and SKEIN_AGENTS agents (default 5, the
# paper's formation), each in its own container on one network, DDS domain SKEIN_DOMAIN
# (default 3). The image is localhost/skein (./skein image). Containers share no /dev/shm, so
# Fast DDS talks UDP between them by itself. docs/containers.md has every variable and output.
#
#   export CONTAINERS_CONF=$PWD/docker/containers.conf      # runc, ulimits, the test subnet
#   SKEIN_AGENTS=8 podman-compose -f docker/compose.yaml -p skein up -d
#   podman wait skein_supervisor_1                          # its exit code is the run's
#   ls runs/compose/                                        # the run folder (a bind mount)
#   podman-compose -f docker/compose.yaml -p skein down -v
#
# The number of agents: podman-compose 1.0.3 (Debian 12) reads deploy.replicas, and ignores
# --scale; docker compose takes either `--scale agent=N` or SKEIN_AGENTS=N; the scenario's
# formation.count is SKEIN_AGENTS in every role, so give SKEIN_AGENTS in both cases.
# Real time instead of lockstep: SKEIN_MODE=realtime SKEIN_RATE=50.
# A fault: podman kill skein_agent_4 (SIGKILL to that UAV's process: its container's init
# passes it on), as the fault matrix's kill.
x-skein: &skein
  image: ${SKEIN_IMAGE:-localhost/skein}
  environment: &env
    SKEIN_SCENARIO: /opt/skein/scenarios/${SKEIN_SCENARIO_NAME:-paper_split}.yaml
    SKEIN_DOMAIN: ${SKEIN_DOMAIN:-3}
    SKEIN_MODE: ${SKEIN_MODE:-lockstep}
    SKEIN_RATE: ${SKEIN_RATE}  # (no ":-" with an empty default: podman-compose 1.0.3 leaves it unexpanded)
    SKEIN_SPEEDUP: ${SKEIN_SPEEDUP:-1}
    SKEIN_SET: formation.count=${SKEIN_AGENTS:-5};${SKEIN_SET}
  networks: [swarm]
  init: true  # a tiny init as PID 1 passes podman/docker stop and kill on to the skein process
  ulimits:    # podman here refuses its default ones (docker/containers.conf sets them too)
    nofile: 10000
    nproc: 5000
  healthcheck:  # healthy while the role's skein process runs (a string: podman-compose 1.0.3
    # pops "CMD" off a list in place, which breaks every service after the first that shares it)
    test: /usr/local/bin/skein-entrypoint health
    interval: 5s
    timeout: 3s
    retries: 2

services:
  supervisor:
    <<: *skein
    command: ["supervisor"]
    environment:
      <<: *env
      SKEIN_OUT: /runs/${SKEIN_RUN_NAME:-compose}
    volumes:
      - ${SKEIN_RUNS:-../runs}:/runs
  radar:
    <<: *skein
    command: ["radar"]
  agent:
    <<: *skein
    command: ["agent"]
    deploy:
      replicas: ${SKEIN_AGENTS:-5}

networks:
  swarm:
    # docker compose sets this subnet; podman-compose 1.0.3 cannot, and takes a /24 of the same
    # range from docker/containers.conf's subnet pool.
    ipam:
      config:
        - subnet: ${SKEIN_SUBNET:-10.77.240.0/24}
