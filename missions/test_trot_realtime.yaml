# Closed-loop test in real time: trot at 1 m/s for 6 s on the wall clock (no fall, few
# unanswered states; see closed_loop.trot_realtime).
name: trot_realtime
start_pose: lying
duration: 12.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vx: 1.0}
  - {t: 10.0, vx: 0.0}
