# Closed-loop test: bound in place and forward at 0.4 m/s (max |roll|, |pitch| bounded).
name: bound
start_pose: standing
duration: 10.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 1.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 2.0, gait: bound}
  - {t: 4.0, vx: 0.4}
  - {t: 8.0, gait: trot, vx: 0.0}
  - {t: 9.0, mode: stand}
