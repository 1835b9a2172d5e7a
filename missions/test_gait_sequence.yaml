# Closed-loop test: stand -> trot -> bound -> pace -> trot -> stand without a fall.
name: gait_sequence
start_pose: lying
duration: 24.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vx: 0.3}
  - {t: 8.0, gait: bound}
  - {t: 12.0, gait: pace}
  - {t: 16.0, gait: trot}
  - {t: 20.0, vx: 0.0}
  - {t: 21.0, mode: stand}
