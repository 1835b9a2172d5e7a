# quadmpc controller settings for the Unitree A1 (quadmpc-service --config deploy/config/a1.yaml).
# Every key is optional (a missing key keeps the built-in default shown here); unknown keys
# are errors. SI units, angles in rad. Gain triples are (hip, thigh, calf) for every leg.

mpc:
  formulation: condensed      # condensed | sparse_all_legs | sparse_stance
  solver: dual_active_set     # dual_active_set (condensed) | admm (sparse_*) | riccati_ipm (sparse_stance)
  horizon_steps: 12           # N, [1, 200]; 12 x 0.03 s = 0.36 s, a trot cycle and a bit
  dt: 0.03                    # MPC step and re-plan period, s, [0.005, 0.1]
  eps_abs: 1.0e-6             # QP absolute tolerance
  eps_rel: 1.0e-6             # QP relative tolerance
  max_iterations: 0           # QP iteration cap; 0 = the solver's default
  warm_start: true            # start each QP from the previous solve
  warm_start_shift: true      # ... shifted by one step (the receding horizon)
  # roll, pitch, yaw, x, y, z, wx, wy, wz, vx, vy, vz
  state_weight: [1, 1, 10, 2, 2, 50, 0, 0, 0.3, 0.2, 0.2, 1.0]
  force_weight: [1.0e-5, 1.0e-5, 1.0e-5]   # per stance leg (fx, fy, fz)
  mu: 0.6                     # friction pyramid coefficient (the MPC's; below the floor's)
  f_min: 5.0                  # N, per stance foot
  f_max: 150.0                # N
  max_plan_age_periods: 4     # older plans are replaced by the balance fallback
  inertia_scale: 0.3          # x composite inertia at the standing pose (legs: 55 % of the mass)
  velocity_integral_gain: 1.0   # 1/s; MPC reference velocity += gain * integral(cmd - measured)
  velocity_integral_limit: 0.3  # m/s, bound of that correction (vx, vy)
  yaw_rate_integral_limit: 0.5  # rad/s (yaw rate)
  height_integral_gain: 2.0     # 1/s, [0, 20]; MPC height reference += gain * integral(cmd - measured)
  height_integral_limit: 0.05   # m, [0, 0.1], bound of that correction
  reference_blend_accel: 5.0    # m/s^2, [0, 50]: the reference velocity starts at the measured one
                                # and reaches the command at this rate (0 = the command at once)

gait:
  period:                     # s, per gait
    stand: 0.5
    trot: 0.28                # issue 20: 0.36 fell from 30 N*s forward pushes at 0.5 m/s
    walk: 0.6
    pace: 0.22
    bound: 0.24
    pronk: 0.25               # issue 20: 0.4 (duty 0.5) fell at 0.5-2.0 m/s
    gallop: 0.3               # issue 20: 0.4 (duty 0.4) fell 0.3 s after it started
  duty:                       # stance fraction per gait, [0.2, 0.95] (stand: always 1)
    trot: 0.5
    walk: 0.75
    pace: 0.5
    bound: 0.5
    pronk: 0.7                # flight 0.3 x 0.25 s = 75 ms
    gallop: 0.6
  step_height: 0.08           # default swing apex above the foothold, m
  liftoff_window: 0.25        # a leg may lift off this late (fraction of its swing)
  early_contact_min_progress: 0.5   # contact believed after this fraction of a swing
  late_timeout: 0.15          # a late foot is declared down after this, s
  late_count_after: 0.006     # a foot this late is counted late (sensing takes a few ms), s
  min_stance_fraction: 0.5    # shortest stance before a liftoff (fraction of nominal)
  use_contact_sensing: true
  prediction_substep: 0.002   # s
  raibert_gain: 1.0
  capture_point_gain: 1.0
  centripetal_gain: 0.5
  max_offset: 0.25            # horizontal foothold reach from the hip, m
  touchdown_velocity: 0.35    # downward foot speed at touchdown, m/s (0.25 stalled the 0.28 s trot at a 2 cm step)
  max_reach_down: 0.08        # a late foot reaches at most this below its foothold, m

gains:                        # kp in [0, 1000], kd in [0, 100]: what the motors accept
  swing_kp: [40, 40, 40]      # N m/rad
  swing_kd: [1.5, 1.5, 1.5]   # N m s/rad
  stance_kd: [0.5, 0.5, 0.5]
  stand_kp: [80, 80, 80]
  stand_kd: [2.5, 2.5, 2.5]
  damp_kd: 2.0
  torque_limit: 33.5          # N m, |tau_ff| clamp, at most the URDF's smallest joint effort
  touchdown_force_ramp: 0.01  # s, a foot that touches down takes its planned force over this long
  leg_gravity_compensation: true   # legs carry their own weight (tau_ff += g(q))

posture:
  stand_up_duration: 1.5      # s, at most 2.5
  sit_down_duration: 1.5      # s
  stand_height: 0.28          # m
  sit_joint: [0.6, 1.2, -2.65]   # hip outward (mirrored on the right), thigh, calf: the power-on pose

limits:
  vx_max: 2.0                 # m/s
  vy_max: 0.8                 # m/s
  yaw_rate_max: 2.5           # rad/s
  height_min: 0.18            # m
  height_max: 0.32
  step_height_min: 0.02
  step_height_max: 0.15
  period_min: 0.2             # s
  period_max: 1.0
  accel_max: 3.0              # command shaping, m/s^2
  yaw_accel_max: 6.0          # rad/s^2
  height_rate_max: 0.2        # m/s

state_check:
  max_speed: 10.0             # m/s
  max_angular_rate: 40.0      # rad/s
  max_joint_speed: 60.0       # rad/s
  joint_limit_margin: 0.3     # rad beyond the URDF limits
  quaternion_norm_tolerance: 0.1
  max_tilt: 1.2               # rad of roll or pitch while standing/walking

# The state the controller steps on (service/estimation): `sensors` = the estimator, from
# SensorState (IMU, encoders, foot force: what a real A1 has); `ground_truth` = the
# simulator's RobotState as it is (oracle mode, for comparison). Flag: --estimation.
estimation:
  source: sensors
  filter: bias_kf             # kf: p, v, four feet (18 states, MIT Cheetah 3 style);
                              # bias_kf: the same + the accelerometer's bias (21 states);
                              # inekf: right-invariant EKF over R, v, p, four feet, gyro and
                              # accelerometer biases (27; Hartley et al. 2020): its own attitude
  noise:                      # standard deviations of the Kalman filter
    accel: 0.5                # process: acceleration, m/s^2 per step
    position: 0.001           # process: trunk position, m per step
    foot: 0.002               # process: a stance foot creeping, m per step
    kinematics_position: 0.003  # measurement: foot relative to trunk, m
    kinematics_velocity: 0.08 # measurement: trunk velocity from a stance foot, m/s
    foot_height: 0.02         # measurement: stance foot on the ground plane, m (how far
                              # the ground may be off it: a 2 cm step)
    zero_velocity: 0.02       # measurement while stationary with < 2 feet down, m/s
    accel_bias_walk: 3.0e-3   # bias_kf: accelerometer bias random walk, m/s^2/sqrt(s) (the sim's)
    accel_bias_initial: 0.1   # bias_kf: bias std at a start, m/s^2 (the sim draws 0.05)
  inekf:                      # noise of the invariant EKF (filter: inekf)
    gyro: 1.0e-3              # process: gyro white noise, rad/s/sqrt(Hz) (the sim's 2.44e-4 x 4)
    accel: 0.01               # process: accelerometer, m/s^2/sqrt(Hz) (the sim's 1.72e-3 x 6)
    foot: 0.02                # process: a stance foot creeping, m/s/sqrt(Hz)
    gyro_bias_walk: 2.0e-5    # process: gyro bias random walk, rad/s/sqrt(s) (the sim's)
    accel_bias_walk: 3.0e-3   # process: accelerometer bias random walk, m/s^2/sqrt(s) (the sim's)
    gyro_bias_initial: 2.0e-3 # gyro bias std at a start, rad/s (the sim's residual: 1e-3)
    accel_bias_initial: 0.1   # accelerometer bias std at a start, m/s^2 (the sim draws 0.05)
    orientation_initial: 0.02 # attitude std at a start (from the AHRS), rad
    kinematics_position: 0.003  # measurement: foot relative to trunk, m
    kinematics_velocity: 0.08 # measurement: trunk velocity from a stance foot, m/s
    foot_height: 0.002        # measurement: stance foot on the ground plane, m
    zero_velocity: 0.02       # measurement while stationary with < 2 feet down, m/s
    ahrs_heading: 0.02        # measurement: the AHRS's yaw (unobservable otherwise), rad; 0 = off
    ahrs_tilt: 0.005          # measurement: the AHRS's roll and pitch, rad; 0 = off (own tilt)
  contact:
    force_offset: [0.0, 0.0, 0.0, 0.0]  # raw reading of an unloaded foot (counts)
    force_gain: [0.2, 0.2, 0.2, 0.2]    # N per count (the sim's nominal 5 counts/N)
    force_on_stance: 8.0      # N: touchdown where the plan expects the foot down
    force_on_swing: 25.0      # N: touchdown of a foot the plan has in the air
    force_off: 4.0            # N: liftoff
    offset_tracking_time: 0.1 # s: offset followed in mid-swing (0 = fixed)
    force_along_calf: true    # the sensor reads along the calf: divided by its vertical part
  divergence:
    slip_velocity: 0.5        # m/s off the other feet's median: a slipping foot
    max_velocity_innovation: 0.35  # m/s RMS ...
    max_position_innovation: 0.04  # m RMS ... for longer than
    max_time: 0.2             # s: diverged (damp, estimator restarts)
    converge_time: 0.2        # s after a start
  stationary_gyro: 0.1        # rad/s: below this and
  stationary_accel: 0.5       # m/s^2 from g: stationary (zero velocity with < 2 feet down)
  stuck_imu_samples: 50       # identical IMU readings in a row: stuck sensor (0 = off)
  sensor_delay: 0.002         # s the sensors lag the command's start: the estimate is
                              # extrapolated by it, sensed touchdowns dated back by it
                              # (the sim's 1 period; 0 = off)
  foot_contact_modulus: 3.54e6 # Pa, Hertz E* of a loaded foot: it sinks (3F/(4E*sqrt r))^(2/3)
                              # (the sim's default contact, 1e7 / 2^1.5 as Simbody combines
                              # two 1e7 surfaces; calibrate a robot's; 0 = rigid)
