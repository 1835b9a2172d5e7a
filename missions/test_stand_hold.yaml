# Closed-loop test: stand up from lying and hold for 5 s (height within 2 cm, tilt < 3 deg).
name: stand_hold
start_pose: lying
duration: 8.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
