# The demo mission (./quadmpc demo): stand up from lying, trot forward, turn, sidestep,
# bound, trot faster, stop, sit down. Times are sim time in s; a field left out keeps
# its previous value. Format: README.md, "Mission files".
name: demo
start_pose: lying
duration: 36.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}                                # stand up from lying
  - {t: 3.0, mode: locomotion, gait: trot, height: 0.28, step_height: 0.08}  # trot in place
  - {t: 4.0, vx: 0.5}                                                  # trot forward 0.5 m/s
  - {t: 9.0, vx: 0.3, yaw_rate: 0.8}                                   # turn left while walking
  - {t: 13.0, vx: 0.0, yaw_rate: 0.0, vy: 0.3}                         # sidestep left
  - {t: 17.0, vy: 0.0}                                                 # trot in place
  - {t: 18.0, gait: bound}                                             # bound in place...
  - {t: 19.0, vx: 0.4}                                                 # ...and forward
  - {t: 23.0, gait: trot, vx: 0.5}                                     # back to trot
  - {t: 24.0, vx: 1.0}                                                 # trot faster
  - {t: 29.0, vx: 0.0}                                                 # stop
  - {t: 31.0, mode: stand}                                             # stand still
  - {t: 32.5, mode: sit}                                               # sit down
