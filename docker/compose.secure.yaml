# DDS Security on top of docker/compose.yaml: every container mounts the host's PKI folder
# SKEIN_PKI (made by `skein pki init`, default the repository's pki/) read-only at /pki, and runs
# its role with --secure /pki (SKEIN_SECURE). docs/security.md, docs/containers.md#dds-security.
#
#   build/release/bin/skein pki init pki --agents 5
#   SKEIN_PKI=$PWD/pki podman-compose -f docker/compose.yaml -f docker/compose.secure.yaml -p skein up -d
services:
  supervisor:
    environment:
      SKEIN_SECURE: /pki
    volumes:
      - ${SKEIN_PKI:-../pki}:/pki:ro
  radar:
    environment:
      SKEIN_SECURE: /pki
    volumes:
      - ${SKEIN_PKI:-../pki}:/pki:ro
  agent:
    environment:
      SKEIN_SECURE: /pki
    volumes:
      - ${SKEIN_PKI:-../pki}:/pki:ro
