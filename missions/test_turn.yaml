# Closed-loop test: turn in place at 1 rad/s for 10 s.
name: turn
start_pose: lying
duration: 16.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, yaw_rate: 1.0}
  - {t: 14.0, yaw_rate: 0.0}
