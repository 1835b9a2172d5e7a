# Closed-loop test: pace at the shortest and a long period, in place and forward.
name: pace_periods
start_pose: standing
duration: 16.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 1.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 2.0, gait: pace, gait_period: 0.20}
  - {t: 3.0, vx: 0.5}
  - {t: 7.0, vx: 0.0}
  - {t: 8.0, gait_period: 0.26}
  - {t: 9.0, vx: 0.5}
  - {t: 13.0, vx: 0.0}
  - {t: 14.0, gait: trot, gait_period: 0}
  - {t: 15.0, mode: stand}
