# quadmpc in containers: the simulator, the MPC service and the demo mission, from one
# image (deploy/Dockerfile; the command picks the role, see deploy/entrypoint.sh).
#
#   docker build -t quadmpc -f deploy/Dockerfile .       # from the repository root
#   docker compose -f deploy/compose.yaml up             # or docker-compose (v1)
#
# Every container uses the host network and host IPC: DDS discovery and traffic stay on
# this host (127.0.0.1 with the loopback profile), and shared memory would work between
# containers (Fast DDS picks it for participants it sees on the same host).
# The default profile is "loopback" (UDP on 127.0.0.1, no shared memory): it also talks
# to participants on the host that run as another user (shared-memory segments made by
# one user cannot be opened by another). QUADMPC_PROFILE=default enables shared memory;
# then every participant, in and out of containers, must run as the same user (uid 10001).
#
# Environment (all optional):
#   QUADMPC_IMAGE    image to run                      (default quadmpc:latest)
#   QUADMPC_DOMAIN   DDS domain id 0..232              (default 0)
#   QUADMPC_PROFILE  loopback | default                (default loopback; for secure, add
#                    -f deploy/compose.secure.yaml: each role's identity mounted read-only)
#   QUADMPC_MISSION  mission of the mission service    (default demo; a name in missions/)
#   QUADMPC_SIM_MODE lockstep | realtime               (default lockstep)
#   QUADMPC_SIM_WAIT_READERS  the sim starts stepping once this many RobotState readers
#                    are matched (default 2: the service and the mission, so the mission
#                    sees its timeline from t = 0; use 1 to run sim + service alone)
#   QUADMPC_OUT      host folder for summary.json and log.csv (default ../out/compose;
#                    it must be writable by uid 10001)
#   QUADMPC_SIM_ARGS, QUADMPC_SERVICE_ARGS, QUADMPC_BRIDGE_ARGS  extra arguments of the
#                    sim, the service and the robot bridge
#
# The mission service ends when the mission does; `up --abort-on-container-exit
# --exit-code-from mission` then stops the others and returns the mission's exit code
# (0: completed, no fall). Without the mission:  docker compose ... up sim service
# The teleop and the C client are in the "tools" profile:
#   docker compose -f deploy/compose.yaml run --rm teleop
#   docker compose -f deploy/compose.yaml run --rm c-client
# A real robot instead of the sim (docs/robots.md): the service and the robot bridge, in
# real time, the bridge's robot side on the robot's network ("robot" profile):
#   QUADMPC_SIM_MODE=realtime QUADMPC_BRIDGE_ARGS="--robot-interface unitree-dds
#     --network-interface 192.168.123.99" docker compose -f deploy/compose.yaml
#     --profile robot up service bridge

x-quadmpc: &quadmpc
  image: ${QUADMPC_IMAGE:-quadmpc:latest}
  network_mode: host
  ipc: host
  environment:
    QUADMPC_DOMAIN: ${QUADMPC_DOMAIN:-0}
    QUADMPC_PROFILE: ${QUADMPC_PROFILE:-loopback}
    QUADMPC_SIM_ARGS: ${QUADMPC_SIM_ARGS:-}
    QUADMPC_SERVICE_ARGS: ${QUADMPC_SERVICE_ARGS:-}
    QUADMPC_BRIDGE_ARGS: ${QUADMPC_BRIDGE_ARGS:-}
    QUADMPC_SIM_MODE: ${QUADMPC_SIM_MODE:-lockstep}   # the service follows the sim's mode

services:
  sim:
    <<: *quadmpc
    # Lock-step by default: the sim waits for the service's answer to every state, so the
    # run is the same on a slow machine (QUADMPC_SIM_MODE=realtime to drive it by hand).
    # It starts stepping once the service and the mission read its state: the mission's
    # commands are on sim time, so a late mission would miss the start of its timeline.
    # The mission's start pose and pushes come from its file.
    command: ["sim", "--mission", "${QUADMPC_MISSION:-demo}", "--mode", "${QUADMPC_SIM_MODE:-lockstep}",
              "--wait-readers", "${QUADMPC_SIM_WAIT_READERS:-2}"]

  service:
    <<: *quadmpc
    command: ["service"]
    healthcheck:
      # Healthy while the service publishes quadmpc/controller_status (read by the C
      # client on Cyclone DDS: `quadmpc-c-client --probe`). The service publishes once
      # the sim steps, so this says "the control loop runs", and the mission cannot wait
      # for it (the sim waits for the mission). Docker runs the check by itself; podman
      # without systemd does not: `podman healthcheck run <container>` runs it once.
      test: ["CMD", "quadmpc-entrypoint", "health"]
      interval: 5s
      timeout: 10s
      retries: 6
      start_period: 20s

  mission:
    <<: *quadmpc
    command: ["mission", "${QUADMPC_MISSION:-demo}", "--out", "/home/quadmpc/out", "--progress", "none"]
    volumes:
      - ${QUADMPC_OUT:-../out/compose}:/home/quadmpc/out
    depends_on:
      - service
      - sim

  teleop:
    <<: *quadmpc
    profiles: ["tools"]
    stdin_open: true
    tty: true
    command: ["teleop"]

  c-client:
    <<: *quadmpc
    profiles: ["tools"]
    command: ["c-client"]

  bridge:
    <<: *quadmpc
    profiles: ["robot"]
    command: ["bridge"]
