# Closed-loop test: a lateral push of 15 N·s (150 N for 0.1 s) while trotting at 0.5 m/s.
name: push_strong
start_pose: lying
duration: 14.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vx: 0.5}
pushes:
  - {t: 8.0, fx: 0, fy: 150, fz: 0, duration: 0.1}
