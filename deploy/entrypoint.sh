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
#   c-client ARGS               quadmpc-c-client (the C client on Cyclone DDS)
#   health                      exit 0 when a ControllerStatus arrives within 4 s
#   help                        this text and the programs in the image
#   anything else               run as a command (e.g. sh)
# Domain and profile come from QUADMPC_DOMAIN and QUADMPC_PROFILE (image default:
# loopback, so containers on the host network talk over 127.0.0.1 only).
set -eu

home=${QUADMPC_HOME:-/opt/quadmpc}

mission_file() {
  case "$1" in
    */*|*.yaml|*.yml) printf '%s\n' "$1" ;;
    *) printf '%s\n' "$home/missions/$1.yaml" ;;
  esac
}

role=${1:-help}
[ $# -gt 0 ] && shift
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
