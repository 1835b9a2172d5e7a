# Closed-loop test: a forward push of 30 N·s (300 N for 0.1 s) while trotting at 0.5 m/s
# (issue 20's sweep cell push_forward_n12_30; it fell with the trot period 0.36 s).
name: push_forward
start_pose: standing
duration: 8.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 1.6, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 2.6, vx: 0.5}
pushes:
  - {t: 5.0, fx: 300, fy: 0, fz: 0, duration: 0.1}
