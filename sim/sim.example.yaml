# quadmpc-sim configuration (quadmpc-sim --config sim/sim.example.yaml). Flags override
# these keys; unknown keys are rejected. Every key is optional.
mode: lockstep          # lockstep (wait for the JointCommand answering each state) | realtime
rate: 500               # Hz, RobotState / control rate; 1 / (rate * step) must be whole
step: 0.0005            # s, physics step (fixed-step semi-explicit Euler), <= 0.001
start_pose: standing    # standing | lying (the A1's power-on pose)
friction: 0.8           # ground friction coefficient
duration: 0             # s of sim time; 0 = until SIGINT/SIGTERM
command_timeout: 5.0    # s wall, lock-step wait per state before counting a miss
resend_period: 0.05     # s wall, lock-step: an unanswered state is published again after this
status_period: 1.0      # s wall between status lines; 0 = none
watchdog_timeout: 0.05  # s sim time without a command before the motors only damp
contact_stiffness: 1.0e7   # Pa, Hertz contact
contact_dissipation: 1.0   # s/m, Hunt-Crossley
visualize: false        # Simbody visualizer window (needs a display)
# urdf: models/a1.urdf  # default: $QUADMPC_URDF, <bin>/../share/quadmpc/models, source tree
# domain: 0             # default: $QUADMPC_DOMAIN or 0
# profile: default      # default | loopback | FILE.xml; default: $QUADMPC_PROFILE
pushes:                 # external forces on the trunk (world frame, N)
  - {t: 5.0, fy: 60, duration: 0.1}
  - "t=8.0,fx=-40,duration=0.2"
