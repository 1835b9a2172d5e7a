# Closed-loop test: sidestep left at 0.3 m/s for 10 s.
name: sidestep
start_pose: lying
duration: 16.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vy: 0.3}
  - {t: 14.0, vy: 0.0}
