# One container per role: the supervisor, the radar and five agents (the paper's formation), on
# one bridge network, lockstep, DDS domain 3. Containers do not share /dev/shm, so Fast DDS
# falls back from shared memory to UDP between them by itself.
#
#   docker compose -f docker/compose.yaml up --abort-on-container-exit
#   ls runs/compose/            # the run folder the supervisor wrote (same files as skein sim)
#
# Real time instead: SKEIN_MODE=realtime SKEIN_RATE=50 docker compose -f docker/compose.yaml up
# A fault: docker kill compose-agent-4-1 (SIGKILL to that UAV's skein process itself).
x-skein: &skein
  image: skein
  build:
    context: ..
    dockerfile: docker/Dockerfile
  environment: &env
    SKEIN_SCENARIO: /opt/skein/scenarios/paper_split.yaml
    SKEIN_DOMAIN: "3"
    SKEIN_MODE: ${SKEIN_MODE:-lockstep}
    SKEIN_RATE: ${SKEIN_RATE:-}
    SKEIN_SPEEDUP: ${SKEIN_SPEEDUP:-1}
  networks: [swarm]
  init: true  # a tiny init as PID 1 passes docker stop/kill on to the skein process

services:
  supervisor:
    <<: *skein
    command: ["supervisor"]
    environment:
      <<: *env
      SKEIN_OUT: /runs/compose
    volumes:
      - ../runs:/runs
  radar:
    <<: *skein
    command: ["radar"]
  agent-1:
    <<: *skein
    command: ["agent"]
    environment: { <<: *env, SKEIN_AGENT_ID: "1" }
  agent-2:
    <<: *skein
    command: ["agent"]
    environment: { <<: *env, SKEIN_AGENT_ID: "2" }
  agent-3:
    <<: *skein
    command: ["agent"]
    environment: { <<: *env, SKEIN_AGENT_ID: "3" }
  agent-4:
    <<: *skein
    command: ["agent"]
    environment: { <<: *env, SKEIN_AGENT_ID: "4" }
  agent-5:
    <<: *skein
    command: ["agent"]
    environment: { <<: *env, SKEIN_AGENT_ID: "5" }

networks:
  swarm: {}
