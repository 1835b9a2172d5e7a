# quadmpc container image: every program in one image; the command picks the role
# (deploy/entrypoint.sh): sim, service, mission, teleop, c-client, or any command.
#
#   docker build -t quadmpc -f deploy/Dockerfile .          (from the repository root)
#   docker run --rm --network host --ipc host quadmpc sim --help
#
# Two stages: "build" has the -dev packages and compiles a portable build (no
# -march=native, no tests, no benchmarks); the runtime stage has only the shared
# libraries the binaries link (found with ldd + dpkg -S in the build stage; Simbody's
# libraries are copied, as its package drags in OpenGL), the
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
# Only what the build and the runtime stage use: a change to README, docs/, tests/ or the
# rest of deploy/ keeps the compiled layer below cached.
COPY CMakeLists.txt CMakePresets.json /opt/quadmpc/
COPY cmake /opt/quadmpc/cmake
COPY idl /opt/quadmpc/idl
COPY service /opt/quadmpc/service
COPY robot /opt/quadmpc/robot
COPY bridge /opt/quadmpc/bridge
COPY sim /opt/quadmpc/sim
COPY clients /opt/quadmpc/clients
COPY models /opt/quadmpc/models
COPY missions /opt/quadmpc/missions
COPY deploy/profiles /opt/quadmpc/deploy/profiles
COPY deploy/config /opt/quadmpc/deploy/config
ARG QUADMPC_BUILD_JOBS=2
# The compiler cache lives in a build cache mount (BuildKit, or podman/buildah): it is
# kept by the engine between builds and is not part of any image. The legacy Docker
# builder (DOCKER_BUILDKIT=0 on a Docker daemon) does not know RUN --mount.
ENV CCACHE_DIR=/var/cache/ccache
RUN --mount=type=cache,target=/var/cache/ccache,id=quadmpc-ccache \
    cmake --preset image -S /opt/quadmpc -B /opt/quadmpc/build \
 && cmake --build /opt/quadmpc/build -j "${QUADMPC_BUILD_JOBS}" \
 && ccache --show-stats

# The programs, and the Debian packages of the shared libraries they link (ldd + dpkg -S).
# Exception: Debian's libsimbody3.7 Depends on OpenGL and GLUT (for the visualizer, which
# the headless programs never load), and with them Mesa and LLVM, a few hundred MB: its
# libraries are copied to /opt/quadmpc/lib instead, and the packages they need (BLAS,
# LAPACK) are installed as usual.
ARG QUADMPC_COPY_LIBS_OF="libsimbody3.7"
RUN set -eu; mkdir -p /opt/quadmpc/bin /opt/quadmpc/lib; \
    find /opt/quadmpc/build -type f -perm -u+x -name 'quadmpc-*' -not -path '*/CMakeFiles/*' \
      -exec install -m 0755 -t /opt/quadmpc/bin {} +; \
    ls /opt/quadmpc/bin; \
    for b in /opt/quadmpc/bin/*; do ldd "$b"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3}' \
      | sort -u | while read -r lib; do \
          owner=$(dpkg -S "$lib" 2>/dev/null || dpkg -S "$(readlink -f "$lib")" 2>/dev/null \
                  || dpkg -S "/usr$lib" 2>/dev/null) || { echo "no package owns $lib" >&2; exit 1; }; \
          echo "${owner%%:*} $lib"; \
        done > /tmp/libs.txt; \
    for p in ${QUADMPC_COPY_LIBS_OF}; do \
      awk -v p="$p" '$1 == p {print $2}' /tmp/libs.txt | xargs -r cp -L -t /opt/quadmpc/lib; \
    done; \
    awk -v skip=" ${QUADMPC_COPY_LIBS_OF} " 'index(skip, " " $1 " ") == 0 {print $1}' /tmp/libs.txt \
      | sort -u > /opt/quadmpc/runtime-packages.txt; \
    echo "runtime packages:"; cat /opt/quadmpc/runtime-packages.txt; \
    echo "copied libraries:"; ls -l /opt/quadmpc/lib

# ---------------------------------------------------------------- runtime stage
FROM debian:bookworm
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/quadmpc/runtime-packages.txt /opt/quadmpc/runtime-packages.txt
RUN apt-get update -q \
 && xargs -a /opt/quadmpc/runtime-packages.txt apt-get install -y -q --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --uid 10001 --user-group --create-home --home-dir /home/quadmpc \
      --shell /usr/sbin/nologin quadmpc

COPY --from=build /opt/quadmpc/lib /opt/quadmpc/lib
RUN echo /opt/quadmpc/lib > /etc/ld.so.conf.d/quadmpc.conf && ldconfig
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
