# Closed-loop test: trot in place for 10 s.
name: trot_in_place
start_pose: lying
duration: 14.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
