# The Skein image: Debian 12 with Fast DDS 2.9.1 from Debian's packages, Skein built from this
# checkout (release preset). One image for every role; docker/entrypoint.sh picks the role.
#
#   docker build -f docker/Dockerfile -t skein .
#   docker run --rm skein sim                      # the reference simulator, no DDS
#   docker compose -f docker/compose.yaml up       # supervisor, radar and 5 agents, one each
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
# The same package list as ./skein setup (which would install them itself as root; listed here
# so that the layer is cached).
RUN apt-get update && apt-get install -y --no-install-recommends \
      cmake ninja-build g++ pkg-config \
      libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev \
      libgtest-dev libgmock-dev libbenchmark-dev \
      gnuplot-nox libfastrtps-dev fastddsgen fastdds-tools \
      clang-format clang-tidy iproute2 iptables procps \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/skein
COPY . /opt/skein
RUN rm -rf build runs && ./skein setup release

VOLUME /runs
ENTRYPOINT ["/opt/skein/docker/entrypoint.sh"]
CMD ["run"]
