# Closed-loop test: pronk in place, then forward at 0.5 m/s (issue 20: in place a roll
# oscillation grew until the fall; forward it fell). Bounds: run_mission_test.py's arguments.
name: pronk
start_pose: standing
duration: 7.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 1.6, mode: locomotion, gait: pronk, step_height: 0.08}
  - {t: 3.0, vx: 0.5}
