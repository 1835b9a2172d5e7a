#!/bin/sh
# Entry point of the quadmpc image: the first argument picks the role.
#   sim [--mission FILE] ARGS   quadmpc-sim; with --mission, the mission's start pose and
#                               pushes are added (quadmpc-mission FILE --print-sim-args);
#                               then the words of $QUADMPC_SIM_ARGS
#   service ARGS                quadmpc-service (the MPC controller), then $QUADMPC_SERVICE_ARGS;
#                               --realtime when QUADMPC_SIM_MODE=realtime, else
#                               --stale-timeout 5 (unless the arguments set either)
#   mission FILE ARGS           quadmpc-mission; FILE may be a name in missions/ ("demo")
#   teleop ARGS                 quadmpc-teleop (needs a terminal: docker run -it)
#   bridge ARGS                 quadmpc-bridge (a real robot's low-level interface), then
#                               $QUADMPC_BRIDGE_ARGS
#   c-client ARGS               quadmpc-c-client (the C client on Cyclone DDS)
#   health                      exit 0 when a ControllerStatus arrives within 4 s
#   help                        this text and the programs in the image
#   anything else               run as a command (e.g. sh)
# Domain and profile come from QUADMPC_DOMAIN and QUADMPC_PROFILE (image default:
# loopback, so containers on the host network talk over 127.0.0.1 only).
# QUADMPC_PROFILE=secure (DDS Security; deploy/compose.secure.yaml): each role uses its
# own identity (QUADMPC_ROLE, default the role: sim, service, mission, teleop, bridge), from
# $QUADMPC_SECURE_DIR (default /run/quadmpc/secure, where compose.secure.yaml mounts the
# role's files read-only): ca_cert.pem, governance.p7s, permissions.p7s,
# <role>_cert.pem, <role>_key.pem. A missing or unreadable file, or the CA's private key
# in the container, stops it before the program starts (exit 78, the file named).
set -eu

home=${QUADMPC_HOME:-/opt/quadmpc}

mission_file() {
  case "$1" in
    */*|*.yaml|*.yml) printf '%s\n' "$1" ;;
    *) printf '%s\n' "$home/missions/$1.yaml" ;;
  esac
}

secure_fail() {
  echo "[quadmpc] secure profile: $*" >&2
  exit 78
}

# Under the secure profile: the identity of $1 must be in the container, readable by its
# user, and the CA's private key must not (it can mint identities).
secure_check() {
  [ "${QUADMPC_PROFILE:-loopback}" = secure ] || return 0
  export QUADMPC_ROLE="${QUADMPC_ROLE:-$1}"
  export QUADMPC_SECURE_DIR="${QUADMPC_SECURE_DIR:-/run/quadmpc/secure}"
  dir=$QUADMPC_SECURE_DIR
  hint="make it on the host with ./quadmpc secure init DIR, then run compose with
  QUADMPC_SECURE_DIR=DIR and -f deploy/compose.yaml -f deploy/compose.secure.yaml"
  [ -d "$dir" ] || secure_fail "no security material: $dir does not exist in the container ($hint)"
  for file in ca_cert.pem governance.p7s permissions.p7s "${QUADMPC_ROLE}_cert.pem" \
              "${QUADMPC_ROLE}_key.pem"; do
    [ -e "$dir/$file" ] || secure_fail "role '$QUADMPC_ROLE' needs $dir/$file, which is missing ($hint)"
    [ -r "$dir/$file" ] || secure_fail "role '$QUADMPC_ROLE' cannot read $dir/$file as uid $(id -u) \
(the keys secure init makes are readable by their owner only: run the containers as that \
user, QUADMPC_UID=\$(id -u) QUADMPC_GID=\$(id -g), as compose.secure.yaml does)"
  done
  [ ! -e "$dir/ca_key.pem" ] || secure_fail "$dir/ca_key.pem (the CA's private key) is in the \
container: mount only the role's files (compose.secure.yaml does), never the CA key"
  echo "[quadmpc] secure profile: role $QUADMPC_ROLE, identity from $dir" >&2
}

role=${1:-help}
[ $# -gt 0 ] && shift
case "$role" in
  sim|service|mission|teleop|bridge) secure_check "$role" ;;
  health|c-client)
    # The probe and the C client are on Cyclone DDS, which is not given an identity.
    [ "${QUADMPC_PROFILE:-loopback}" != secure ] \
      || secure_fail "'$role' runs the Cyclone DDS C client, which cannot join the secure profile" ;;
esac
case "$role" in
  sim)
    if [ "${1:-}" = "--mission" ]; then
      [ $# -ge 2 ] || { echo "sim --mission needs a file" >&2; exit 2; }
      file=$(mission_file "$2")
      shift 2
      sim_args=$(quadmpc-mission "$file" --print-sim-args)
      echo "[quadmpc] sim flags from $file: $sim_args" >&2
      # The flags are simple words (--start-pose lying, --push t=..,fx=..): split them.
      # shellcheck disable=SC2086
      exec quadmpc-sim $sim_args "$@" ${QUADMPC_SIM_ARGS:-}
    fi
    # shellcheck disable=SC2086
    exec quadmpc-sim "$@" ${QUADMPC_SIM_ARGS:-} ;;
  service)
    # The service follows the sim's mode (QUADMPC_SIM_MODE): --realtime with a real-time
    # sim; in lock-step, 5 wall seconds without a state before it damps (not 1), so a
    # loaded machine that stalls the sim for a moment does not make the robot fall.
    case "$* ${QUADMPC_SERVICE_ARGS:-}" in
      *--realtime*|*--stale-timeout*) mode_args="" ;;
      *) if [ "${QUADMPC_SIM_MODE:-lockstep}" = realtime ]; then mode_args="--realtime"
         else mode_args="--stale-timeout 5"; fi ;;
    esac
    # shellcheck disable=SC2086
    exec quadmpc-service $mode_args "$@" ${QUADMPC_SERVICE_ARGS:-} ;;
  mission)
    [ $# -ge 1 ] || { echo "mission needs a file or a name in $home/missions" >&2; exit 2; }
    file=$(mission_file "$1")
    shift
    exec quadmpc-mission "$file" "$@" ;;
  teleop) exec quadmpc-teleop "$@" ;;
  bridge)
    # shellcheck disable=SC2086
    exec quadmpc-bridge "$@" ${QUADMPC_BRIDGE_ARGS:-} ;;
  c-client) exec quadmpc-c-client "$@" ;;
  health) exec quadmpc-c-client --probe --wait 4 ;;
  help|-h|--help)
    sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//'
    echo
    echo "programs in $home/bin:"
    ls "$home/bin" | sed 's/^/  /'
    echo "missions in $home/missions:"
    ls "$home/missions" 2>/dev/null | sed 's/^/  /' ;;
  *) exec "$role" "$@" ;;
esac
