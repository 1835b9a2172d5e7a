#!/usr/bin/env bash
# The container test (./quadmpc test-containers): builds the image from deploy/Dockerfile,
# runs the compose demo (deploy/compose.yaml: sim + service + mission) to completion, and
# checks the mission summary: completed, stood up, no fall. Then removes what it created
# (containers, the image it built, a base image it made, the engine it started).
#
# Engine: a running Docker (docker CLI + compose), or else podman behind the docker CLI:
# the script starts `podman system service` on a private socket and points DOCKER_HOST
# at it (DOCKER_BUILDKIT=0). When no registry can be reached, the debian:bookworm base
# image is made locally from Debian's packages with mmdebstrap.
# Exit codes:
#   0   passed
#   1   the image or the demo failed a check (the summary and the container logs are printed)
#   2   bad option
#   3   the image build failed (the end of the build log is printed, and its path)
#   77  no container engine available (nothing was built or run)
# Logs: out/containers/ (build.log, compose.log, <service>.log, summary.json).
# The compiler cache of the image build (a build cache mount, id quadmpc-ccache) is kept by
# the engine for the next build; it is not an image (podman: /var/tmp/buildah-cache).
#
# Options:
#   --keep          keep the images (built and base) for a faster next run
#   --image NAME    tag of the image to build (default quadmpc:test-<pid>)
#   --no-build      use --image NAME as it is (not built, not removed)
#   --mission NAME  mission of the demo (default demo; a name in missions/)
#   --timeout S     wall seconds allowed for the compose run (default 1800)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KEEP=0
BUILD=1
IMAGE="quadmpc:test-$$"
MISSION=demo
RUN_TIMEOUT=1800
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) KEEP=1 ;;
    --no-build) BUILD=0 ;;
    --image) IMAGE=$2; shift ;;
    --mission) MISSION=$2; shift ;;
    --timeout) RUN_TIMEOUT=$2; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

say() { printf '[test-containers] %s\n' "$*" >&2; }
fail() { say "FAILED: $*"; exit 1; }
build_failed() { say "FAILED: $*"; exit 3; }

WORK=$(mktemp -d /tmp/quadmpc-containers.XXXXXX)
LOGS="$ROOT/out/containers"
mkdir -p "$LOGS"
PROJECT="quadmpc-test-$$"
PODMAN_PID=""
HEALTH_PID=""
BASE_CREATED=0
IMAGE_BUILT=0
COMPOSE=()

cleanup() {
  local status=$?
  set +e
  if [ ${#COMPOSE[@]} -gt 0 ]; then
    say "removing the compose project $PROJECT"
    "${COMPOSE[@]}" -p "$PROJECT" -f "$ROOT/deploy/compose.yaml" down --volumes --remove-orphans \
      >>"$LOGS/compose.log" 2>&1
  fi
  if [ "$KEEP" = 0 ] && [ "$IMAGE_BUILT" = 1 ]; then
    # The image, and every image this run added: the build stage and the layers of both
    # stages that were not there before (podman keeps them as untagged images).
    local created
    created=$(comm -13 "$WORK/images-before" <(image_ids))
    say "removing image $IMAGE and $(printf '%s' "$created" | grep -c . || true) images this run created"
    docker rmi -f "$IMAGE" >/dev/null 2>&1
    for _ in 1 2 3; do
      created=$(comm -13 "$WORK/images-before" <(image_ids))
      [ -n "$created" ] || break
      # shellcheck disable=SC2086
      docker rmi -f $created >/dev/null 2>&1
    done
  fi
  if [ "$KEEP" = 0 ] && [ "$BASE_CREATED" = 1 ]; then
    say "removing the base image debian:bookworm made by this run"
    docker rmi -f debian:bookworm >/dev/null 2>&1
  fi
  [ -z "$HEALTH_PID" ] || kill "$HEALTH_PID" 2>/dev/null
  if [ -n "$PODMAN_PID" ]; then
    say "stopping the podman service (pid $PODMAN_PID)"
    kill "$PODMAN_PID" 2>/dev/null
    wait "$PODMAN_PID" 2>/dev/null
  fi
  rm -rf "$WORK"
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Every image id of the engine, intermediate ones included, sorted.
image_ids() { docker images -aq --no-trunc 2>/dev/null | sort -u; }

no_engine() {
  say "no container engine available: $*"
  say "install Docker (with the compose plugin), or on Debian 12:"
  say "  apt-get install podman runc mmdebstrap docker-compose   (plus a docker CLI)"
  say "nothing was built or run (exit 77)"
  exit 77
}

# ---------------------------------------------------------------- engine
command -v docker >/dev/null || no_engine "the docker command-line client is not installed"
if docker info >/dev/null 2>&1; then
  say "engine: the Docker daemon at ${DOCKER_HOST:-the default socket}"
elif command -v podman >/dev/null; then
  # podman behind the docker CLI, on a private socket. Its settings for this run only:
  # crun fails on hybrid cgroup hosts, and the default rlimits can be refused.
  {
    echo '[containers]'
    echo 'default_ulimits = []'
    if command -v runc >/dev/null; then printf '[engine]\nruntime = "runc"\n'; fi
  } >"$WORK/containers.conf"
  export CONTAINERS_CONF="$WORK/containers.conf"
  podman system service --time=0 "unix://$WORK/podman.sock" >"$LOGS/podman.log" 2>&1 &
  PODMAN_PID=$!
  export DOCKER_HOST="unix://$WORK/podman.sock" DOCKER_BUILDKIT=0
  for _ in $(seq 50); do docker info >/dev/null 2>&1 && break; sleep 0.2; done
  docker info >/dev/null 2>&1 || no_engine "podman system service did not come up ($LOGS/podman.log)"
  say "engine: podman $(podman --version | awk '{print $3}') behind the docker CLI (pid $PODMAN_PID)"
else
  no_engine "docker cannot reach a daemon and podman is not installed"
fi
if docker compose version >/dev/null 2>&1; then
  COMPOSE=(docker compose)
elif command -v docker-compose >/dev/null; then
  COMPOSE=(docker-compose)
else
  no_engine "neither 'docker compose' nor docker-compose is installed"
fi
say "compose: $("${COMPOSE[@]}" version 2>/dev/null | head -n 1)"

# ---------------------------------------------------------------- base image
if docker image inspect debian:bookworm >/dev/null 2>&1; then
  say "base image debian:bookworm: present"
elif timeout 120 docker pull debian:bookworm >"$LOGS/pull.log" 2>&1; then
  say "base image debian:bookworm: pulled"
  BASE_CREATED=1
elif command -v mmdebstrap >/dev/null; then
  say "no registry: making debian:bookworm from Debian's packages (mmdebstrap, about a minute)"
  mmdebstrap --variant=minbase bookworm "$WORK/bookworm.tar" >"$LOGS/mmdebstrap.log" 2>&1 \
    || build_failed "mmdebstrap failed ($LOGS/mmdebstrap.log)"
  if [ -n "$PODMAN_PID" ]; then
    podman import "$WORK/bookworm.tar" docker.io/library/debian:bookworm >/dev/null
  else
    docker import "$WORK/bookworm.tar" debian:bookworm >/dev/null
  fi
  rm -f "$WORK/bookworm.tar"
  BASE_CREATED=1
  say "base image debian:bookworm: made locally"
else
  build_failed "no debian:bookworm image, no registry, and no mmdebstrap to make one"
fi

# ---------------------------------------------------------------- build
if [ "$BUILD" = 1 ]; then
  say "building $IMAGE (slow on 2 cores; log: out/containers/build.log)"
  start=$SECONDS
  image_ids >"$WORK/images-before"
  IMAGE_BUILT=1
  if ! docker build --network host -t "$IMAGE" -f "$ROOT/deploy/Dockerfile" "$ROOT" \
      >"$LOGS/build.log" 2>&1; then
    tail -n 40 "$LOGS/build.log" >&2
    build_failed "image build failed after $((SECONDS - start)) s; the whole log: $LOGS/build.log"
  fi
  say "built $IMAGE in $((SECONDS - start)) s"
else
  docker image inspect "$IMAGE" >/dev/null 2>&1 || fail "--no-build: no image $IMAGE"
  say "using the image $IMAGE as it is (--no-build)"
fi
say "image size: $(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1 / 1e6}')"
# Runs a container detached, waits for it, keeps its output in $WORK/check.out, removes it.
# (Not `docker run --rm`: through podman's API it loses the exit code, and attaching
# fails with some docker CLIs: "unable to upgrade to tcp, received 409".)
checks=0
run_check() {
  checks=$((checks + 1))
  local name="quadmpc-check-$$-$checks" rc
  if docker run -d --name "$name" "$@" >/dev/null 2>"$WORK/check.out"; then
    rc=$(docker wait "$name" 2>>"$WORK/check.out" | tail -n 1)
    docker logs "$name" >"$WORK/check.out" 2>&1 || true
  fi
  docker rm -f "$name" >/dev/null 2>&1 || true
  case "${rc:-}" in ''|*[!0-9]*) rc=125 ;; esac
  return "$rc"
}
run_check "$IMAGE" help || fail "the image does not run: $(cat "$WORK/check.out")"
cp "$WORK/check.out" "$LOGS/image-help.txt"
run_check --entrypoint id "$IMAGE" -un || fail "id failed in the image"
user=$(tr -d '\r\n' <"$WORK/check.out")
[ "$user" = quadmpc ] || fail "the image runs as '$user', not the unprivileged user quadmpc"
missing=""
for program in quadmpc-sim quadmpc-service quadmpc-mission quadmpc-c-client; do
  run_check --entrypoint sh "$IMAGE" -c "command -v $program" || missing="$missing $program"
done
[ -z "$missing" ] || fail "the image lacks:$missing (is that part built yet?); it has: $(sed -n '/^programs in/,/^missions in/p' "$LOGS/image-help.txt" | grep -o 'quadmpc-[a-z-]*' | tr '\n' ' ')"
[ -f "$ROOT/missions/$MISSION.yaml" ] || fail "no mission missions/$MISSION.yaml"

# ---------------------------------------------------------------- the compose demo
domain=$((1 + RANDOM % 232))
RESULTS="$WORK/out"
mkdir -p "$RESULTS" && chmod 0777 "$RESULTS"   # written by the image's user (uid 10001)
export QUADMPC_IMAGE="$IMAGE" QUADMPC_DOMAIN="$domain" QUADMPC_PROFILE=loopback \
       QUADMPC_MISSION="$MISSION" QUADMPC_OUT="$RESULTS"
say "compose demo: mission $MISSION, domain $domain, profile loopback (log: out/containers/compose.log)"
start=$SECONDS
status=0
# The service's healthcheck, watched during the run: the service must become healthy.
# podman runs healthchecks from systemd timers, which containers started through its API
# without systemd do not get: run the check here (Docker runs it by itself).
(
  while sleep 4; do
    service_container=$("${COMPOSE[@]}" -p "$PROJECT" -f "$ROOT/deploy/compose.yaml" ps -q service \
                          2>/dev/null) || continue
    [ -n "$service_container" ] || continue
    if [ -n "$PODMAN_PID" ]; then
      podman healthcheck run "$service_container" >/dev/null 2>&1 && h=healthy || h=unhealthy
    else
      h=$(docker inspect -f '{{if .State.Health}}{{.State.Health.Status}}{{end}}' \
            "$service_container" 2>/dev/null) || continue
    fi
    echo "$((SECONDS - start)) $h"
  done >"$WORK/health"
) &
HEALTH_PID=$!
timeout "$RUN_TIMEOUT" "${COMPOSE[@]}" -p "$PROJECT" -f "$ROOT/deploy/compose.yaml" up \
  --abort-on-container-exit --exit-code-from mission >"$LOGS/compose.log" 2>&1 || status=$?
kill "$HEALTH_PID" 2>/dev/null; wait "$HEALTH_PID" 2>/dev/null || true; HEALTH_PID=""
cp "$WORK/health" "$LOGS/health.txt" 2>/dev/null || true
say "compose finished in $((SECONDS - start)) s, mission exit code $status"
# Each container's own log, kept in out/containers/ (the compose log interleaves them).
for service in sim service mission; do
  "${COMPOSE[@]}" -p "$PROJECT" -f "$ROOT/deploy/compose.yaml" logs --no-color "$service" \
    >"$LOGS/$service.log" 2>&1 || true
done
grep -E '\[mission\]|quadmpc-mission:' "$LOGS/compose.log" | tail -n 5 >&2 || true

# On a failed demo: the summary (when there is one) and the end of every container's log.
demo_failed() {
  say "FAILED: $*"
  if [ -s "$RESULTS/summary.json" ]; then
    say "mission summary ($LOGS/summary.json):"
    python3 - "$RESULTS/summary.json" <<'PY' >&2 || cat "$RESULTS/summary.json" >&2
import json, sys
s = json.load(open(sys.argv[1]))
s.pop("segments", None)
print(json.dumps(s, indent=1, sort_keys=True))
PY
  else
    say "no mission summary was written"
  fi
  for service in sim service mission; do
    say "---- last 30 lines of the $service container ($LOGS/$service.log)"
    tail -n 30 "$LOGS/$service.log" >&2
  done
  if [ -n "$PODMAN_PID" ]; then
    say "---- container states"
    docker ps -a --filter "name=$PROJECT" --format '{{.Names}} {{.Status}}' >&2 || true
  fi
  exit 1
}

summary="$RESULTS/summary.json"
[ -s "$summary" ] || demo_failed "no mission summary ($summary), mission exit code $status"
cp "$summary" "$LOGS/summary.json"
python3 - "$summary" <<'PY' || demo_failed "the mission summary says the run failed"
import json, sys
s = json.load(open(sys.argv[1]))
def num(v, fmt):
    return "n/a" if v is None else fmt % v
solve = s.get("mpc_solve_ms") or {}
lat = s.get("control_latency_ms") or {}
run = s.get("run") or {}
print("[test-containers] summary: outcome=%s fell=%s stood_up=%s duration_s=%s distance_m=%s" % (
    s.get("outcome"), s.get("fell"), s.get("stood_up"), s.get("duration_s"),
    num(s.get("distance_m"), "%.2f")), file=sys.stderr)
print("[test-containers] tracking: vx RMS %s m/s, vy RMS %s m/s, yaw rate RMS %s rad/s, height RMS %s m" % (
    num(s.get("vx_rms_error"), "%.3f"), num(s.get("vy_rms_error"), "%.3f"),
    num(s.get("yaw_rate_rms_error"), "%.3f"), num(s.get("height_rms_error"), "%.4f")), file=sys.stderr)
print("[test-containers] MPC solve: p50 %s ms, p99 %s ms, max %s ms (%s solves); control latency p50 %s ms, p99 %s ms" % (
    num(solve.get("p50"), "%.3f"), num(solve.get("p99"), "%.3f"), num(solve.get("max"), "%.3f"),
    solve.get("count"), num(lat.get("p50"), "%.3f"), num(lat.get("p99"), "%.3f")), file=sys.stderr)
print("[test-containers] run: realtime factor %s, wall %s s, domain %s, profile %s" % (
    num(run.get("realtime_factor"), "%.2f"), num(run.get("wall_time_s"), "%.1f"),
    run.get("domain"), run.get("profile")), file=sys.stderr)
ok = (s.get("fell") is False and s.get("stood_up") is True
      and s.get("outcome", "completed") == "completed")
# The mission's commands are on sim time: it must have seen its timeline from the start
# (the sim waits for the mission before it steps).
first = (s.get("segments") or [{}])[0].get("t_start")
if first is not None and first > 0.5:
    print("[test-containers] the mission joined at sim time %.2f s, not at the start" % first,
          file=sys.stderr)
    ok = False
sys.exit(0 if ok else 1)
PY
[ "$status" = 0 ] || demo_failed "the mission exited with $status"
healthy_at=$(awk '$2 == "healthy" {print $1; exit}' "$LOGS/health.txt" 2>/dev/null)
[ -n "$healthy_at" ] || demo_failed "the service never reported healthy (checks: $(tr '\n' ' ' <"$LOGS/health.txt" 2>/dev/null))"
say "service healthcheck: healthy ${healthy_at} s after up"
say "PASSED: the compose demo ran to completion and the robot did not fall"
