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
# platform: {x_min: 1.0, x_max: 3.0, height: 0.02}  # m: a box for the feet across every y
                        # (top face only; >= 0.35 m from x = 0; off by default)
pushes:                 # external forces on the trunk (world frame, N)
  - {t: 5.0, fy: 60, duration: 0.1}
  - "t=8.0,fx=-40,duration=0.2"
# The sensor model behind quadmpc/sensor_state (README "Sensor model"); A1-like defaults.
# Flags: the same names with '-' (--sensor-noise off, --gyro-noise-density 3e-4, ...).
sensor_noise: on               # off = perfect sensors (exact IMU, q, qd, tau; foot_force_raw in N)
sensor_delay: 1                # control periods, 0..10: SensorState k carries period k - delay
sensor_seed: 1                 # the same seed gives a bit-identical SensorState stream
gyro_noise_density: 2.44e-4    # rad/s/sqrt(Hz) (0.014 deg/s/sqrt(Hz)); std per sample * sqrt(rate)
gyro_bias_random_walk: 2.0e-5  # rad/s/sqrt(s)
gyro_bias_initial: 1.0e-3      # rad/s, std of each axis' bias at start
accel_noise_density: 1.72e-3   # m/s^2/sqrt(Hz) (175 ug/sqrt(Hz))
accel_bias_random_walk: 3.0e-3 # m/s^2/sqrt(s)
accel_bias_initial: 0.05       # m/s^2, std of each axis' bias at start
tilt_noise: 1.7e-3             # rad, AHRS roll/pitch white noise (no drift: gravity-referenced)
yaw_drift_rate: 1.4544e-4      # rad/s = 0.5 deg/min, sign from the seed (6-axis IMU, no magnetometer)
yaw_random_walk: 1.0e-4        # rad/sqrt(s), on top of the drift
encoder_resolution: 4.214e-5   # rad = 2 pi / (16384 * 9.1); 0 = none; qd = finite difference of q
torque_noise: 0.1              # N m, on tau_est
foot_force_gain: 5.0           # counts/N, mean over the feet
foot_force_gain_spread: 0.1    # relative std of each foot's gain
foot_force_offset: 20.0        # counts, std of each foot's unloaded reading
foot_force_noise: 3.0          # counts per sample
foot_force_along_calf: on      # the sensor reads the ground force along the calf axis
imu_stuck_at: -1               # fault: from this sim time [s] the IMU repeats its reading; < 0 = never
