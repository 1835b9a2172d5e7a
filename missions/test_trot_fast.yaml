# Closed-loop test: trot forward at 1.5 m/s for 10 s (mean vx within 10 %, no fall).
name: trot_fast
start_pose: lying
duration: 16.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vx: 1.5}
  - {t: 14.0, vx: 0.0}
