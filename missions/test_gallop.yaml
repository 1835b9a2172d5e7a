# Closed-loop test: gallop in place, then forward at 1.0 m/s (issue 20: the gallop fell
# 0.3 s after it started, at every speed). Bounds: run_mission_test.py's arguments.
name: gallop
start_pose: standing
duration: 7.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 1.6, mode: locomotion, gait: gallop, step_height: 0.08}
  - {t: 3.0, vx: 1.0}
