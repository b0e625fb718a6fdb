# The Skein images, multi-stage. The base image is a build argument; by default it is the local
# Debian 12 that ./skein image makes with debootstrap (no registry is needed).
#
#   ./skein image                  base image (once, cached) + runtime image localhost/skein
#   podman build -f docker/Dockerfile --target runtime -t localhost/skein .   (the same, by hand)
#
# Stages:
#   builder   the toolchain from docker/packages/build.txt, Skein built from this checkout
#             (release preset), the binary stripped
#   runtime-libs  the base plus docker/packages/runtime.txt only (shared libraries), the QoS
#             profiles, the entry script and the scenarios
#   runtime   runtime-libs + the builder's binary (the default target)
#   prebuilt  runtime-libs + a binary built outside (build arg SKEIN_BINARY, a path in the build
#             context): ./skein image --binary and the container test use it, without a builder
ARG BASE=localhost/debian:12

FROM ${BASE} AS builder
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/packages/build.txt /tmp/packages.txt
RUN apt-get update \
    && sed 's/#.*//' /tmp/packages.txt | xargs apt-get install -y --no-install-recommends \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/skein
COPY . /opt/skein
# (cmake itself, not ./skein setup: that would also install the launching host's packages.)
RUN rm -rf build runs && cmake --preset release && cmake --build --preset release \
    && mkdir -p /out && strip -o /out/skein build/release/bin/skein

FROM ${BASE} AS runtime-libs
ENV DEBIAN_FRONTEND=noninteractive
COPY docker/packages/runtime.txt /tmp/packages.txt
RUN apt-get update \
    && sed 's/#.*//' /tmp/packages.txt | xargs apt-get install -y --no-install-recommends \
    && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /tmp/packages.txt \
       /usr/share/doc/*/changelog* /usr/share/man/* /usr/share/info/*
ENV SKEIN_BIN=/usr/local/bin/skein SKEIN_SCENARIO=/opt/skein/scenarios/paper_split.yaml
COPY scenarios /opt/skein/scenarios
COPY transport/qos /usr/local/share/skein/qos
COPY docker/entrypoint.sh /usr/local/bin/skein-entrypoint
ENTRYPOINT ["/usr/local/bin/skein-entrypoint"]
CMD ["run"]

FROM runtime-libs AS prebuilt
ARG SKEIN_BINARY=build/release/bin/skein
COPY ${SKEIN_BINARY} /usr/local/bin/skein

FROM runtime-libs AS runtime
COPY --from=builder /out/skein /usr/local/bin/skein
