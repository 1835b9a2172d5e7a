#!/usr/bin/env bash
# ./quadmpc drive [--start-pose lying|standing] [teleop flags...]
# Starts quadmpc-sim and quadmpc-service in real-time mode in the background (logs in
# out/drive/) and the keyboard teleop in this terminal; stops them when the teleop exits.
# DDS: $QUADMPC_DOMAIN (default: a random domain, printed) and $QUADMPC_PROFILE
# (default loopback). Other clients can join with the same --domain.
set -euo pipefail

BUILD=${1:?usage: drive.sh BUILD_DIR [--start-pose lying|standing] [teleop flags...]}
shift
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
START_POSE=lying
if [ "${1:-}" = "--start-pose" ]; then START_POSE=${2:?--start-pose needs lying or standing}; shift 2; fi

say() { printf '[drive] %s\n' "$*" >&2; }
# The program's place in the build tree, as ./quadmpc knows it.
program() { QUADMPC_BUILD_DIR="$BUILD" "$ROOT/quadmpc" path "$1"; }

if [ ! -t 0 ] || [ ! -t 1 ]; then
  say "drive needs a terminal for the keyboard teleop (stdin/stdout are not one)."
  say "For scripts: ./quadmpc teleop --send mode=locomotion gait=trot vx=0.4"
  exit 2
fi
missing=()
SIM=$(program quadmpc-sim); SERVICE=$(program quadmpc-service); TELEOP=$(program quadmpc-teleop)
[ -x "$SIM" ] || missing+=("quadmpc-sim (the simulator): $SIM")
[ -x "$SERVICE" ] || missing+=("quadmpc-service (the controller): $SERVICE")
[ -x "$TELEOP" ] || missing+=("quadmpc-teleop (the keyboard teleop): $TELEOP")
if [ ${#missing[@]} -gt 0 ]; then
  say "cannot drive: not built in $BUILD:"
  for m in "${missing[@]}"; do say "  $m"; done
  exit 3
fi

export QUADMPC_DOMAIN=${QUADMPC_DOMAIN:-$((1 + RANDOM % 232))}
export QUADMPC_PROFILE=${QUADMPC_PROFILE:-loopback}
LOGS="$ROOT/out/drive"
mkdir -p "$LOGS"
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

say "domain $QUADMPC_DOMAIN, profile $QUADMPC_PROFILE; logs in $LOGS"
# Real-time scheduling for both, e.g. QUADMPC_RT_ARGS="--rt-priority 80 --mlockall".
read -r -a rt_args <<<"${QUADMPC_RT_ARGS:-}"
"$SERVICE" --realtime "${rt_args[@]}" >"$LOGS/service.log" 2>&1 </dev/null &
pids+=($!)
"$SIM" --mode realtime --start-pose "$START_POSE" "${rt_args[@]}" >"$LOGS/sim.log" 2>&1 </dev/null &
pids+=($!)
sleep 0.5
for i in "${!pids[@]}"; do
  if ! kill -0 "${pids[$i]}" 2>/dev/null; then
    name=$([ "$i" = 0 ] && echo service || echo sim)
    say "quadmpc-$name exited at start; the end of its log:"
    tail -n 20 "$LOGS/$name.log" >&2
    exit 1
  fi
done
say "sim and service running; starting the teleop (u: stand up, 1: trot, w/a/s/d/q/e: move, Esc: quit)"
set +e
"$TELEOP" "$@"
status=$?
set -e
say "teleop exited ($status); stopping sim and service"
exit "$status"
