# quadmpc container image: every program in one image; the command picks the role
# (deploy/entrypoint.sh): sim, service, mission, teleop, c-client, or any command.
#
#   docker build -t quadmpc -f deploy/Dockerfile .          (from the repository root)
#   docker run --rm --network host --ipc host quadmpc sim --help
#
# Two stages: "build" has the -dev packages and compiles a portable build (no
# -march=native, no tests, no benchmarks); the runtime stage has only the shared
# libraries the binaries link (found with ldd + dpkg -S in the build stage), the
# binaries, models/, missions/, deploy/profiles/ and deploy/config/, and runs as the
# unprivileged user "quadmpc" (uid 10001).
# Everything lives under /opt/quadmpc in both stages, so paths compiled into the
# binaries (the source tree's deploy/profiles, models/, ...) hold in the runtime image.

# ---------------------------------------------------------------- build stage
FROM debian:bookworm AS build
ARG DEBIAN_FRONTEND=noninteractive
# The apt layer comes before the sources, so a source change does not reinstall it.
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends \
      g++ cmake ninja-build pkg-config ca-certificates file \
      libeigen3-dev libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless \
      liburdfdom-dev libsimbody-dev cyclonedds-dev cyclonedds-tools \
      libyaml-cpp-dev libcli11-dev nlohmann-json3-dev \
 && rm -rf /var/lib/apt/lists/*

# ccache (its own layer, so the big layer above stays cached): with the build cache mount
# below, a rebuild after a source change recompiles only what changed.
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends ccache \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/quadmpc
COPY . /opt/quadmpc
# Data folders the runtime stage copies, present even while a part is not written yet.
RUN mkdir -p models missions deploy/profiles deploy/config
ARG QUADMPC_BUILD_JOBS=2
# The compiler cache lives in a build cache mount (BuildKit, or podman/buildah): it is
# kept by the engine between builds and is not part of any image. The legacy Docker
# builder (DOCKER_BUILDKIT=0 on a Docker daemon) does not know RUN --mount.
ENV CCACHE_DIR=/var/cache/ccache
RUN --mount=type=cache,target=/var/cache/ccache,id=quadmpc-ccache \
    cmake -S /opt/quadmpc -B /opt/quadmpc/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DQUADMPC_NATIVE=OFF -DQUADMPC_BUILD_TESTS=OFF -DQUADMPC_BUILD_BENCH=OFF \
 && cmake --build /opt/quadmpc/build -j "${QUADMPC_BUILD_JOBS}" \
 && ccache --show-stats

# The programs, and the Debian packages of the shared libraries they link.
RUN set -eu; mkdir -p /opt/quadmpc/bin; \
    find /opt/quadmpc/build -type f -perm -u+x -name 'quadmpc-*' -not -path '*/CMakeFiles/*' \
      -exec install -m 0755 -t /opt/quadmpc/bin {} +; \
    ls /opt/quadmpc/bin; \
    for b in /opt/quadmpc/bin/*; do ldd "$b"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3}' \
      | sort -u | while read -r lib; do \
          dpkg -S "$lib" 2>/dev/null || dpkg -S "$(readlink -f "$lib")" 2>/dev/null \
          || dpkg -S "/usr$lib" 2>/dev/null || { echo "no package owns $lib" >&2; exit 1; }; \
        done | cut -d: -f1 | sort -u > /opt/quadmpc/runtime-packages.txt; \
    echo "runtime packages:"; cat /opt/quadmpc/runtime-packages.txt

# ---------------------------------------------------------------- runtime stage
FROM debian:bookworm
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/quadmpc/runtime-packages.txt /opt/quadmpc/runtime-packages.txt
RUN apt-get update -q \
 && xargs -a /opt/quadmpc/runtime-packages.txt apt-get install -y -q --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --uid 10001 --user-group --create-home --home-dir /home/quadmpc \
      --shell /usr/sbin/nologin quadmpc

COPY --from=build /opt/quadmpc/bin /opt/quadmpc/bin
COPY --from=build /opt/quadmpc/models /opt/quadmpc/models
COPY --from=build /opt/quadmpc/missions /opt/quadmpc/missions
COPY --from=build /opt/quadmpc/deploy/profiles /opt/quadmpc/deploy/profiles
COPY --from=build /opt/quadmpc/deploy/config /opt/quadmpc/deploy/config
COPY deploy/entrypoint.sh /opt/quadmpc/bin/quadmpc-entrypoint
# <bin>/../share/quadmpc/ is where the programs look for profiles, models, ... first.
RUN chmod 0755 /opt/quadmpc/bin/quadmpc-entrypoint \
 && mkdir -p /opt/quadmpc/share/quadmpc \
 && ln -s /opt/quadmpc/deploy/profiles /opt/quadmpc/share/quadmpc/profiles \
 && ln -s /opt/quadmpc/deploy/config /opt/quadmpc/share/quadmpc/config \
 && ln -s /opt/quadmpc/models /opt/quadmpc/share/quadmpc/models \
 && ln -s /opt/quadmpc/missions /opt/quadmpc/share/quadmpc/missions

ENV PATH=/opt/quadmpc/bin:$PATH \
    QUADMPC_HOME=/opt/quadmpc \
    QUADMPC_DOMAIN=0 \
    QUADMPC_PROFILE=loopback
USER quadmpc
WORKDIR /home/quadmpc
ENTRYPOINT ["/opt/quadmpc/bin/quadmpc-entrypoint"]
CMD ["help"]
