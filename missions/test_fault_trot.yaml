# Fault tests (tests/faults): stand, then trot forward at 0.5 m/s; the fault comes at 4 s.
name: fault_trot
start_pose: lying
duration: 6.5
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 2.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 2.5, vx: 0.5}
