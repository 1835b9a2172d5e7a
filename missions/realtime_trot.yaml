# Real-time trot: 60 s at 1 m/s (issue 19: real time that holds). Run it with
#   ./quadmpc demo --realtime --mission missions/realtime_trot.yaml [--rt-priority 80 --mlockall]
# beside a loaded machine; the summary gives falls, unanswered states and control latency.
name: realtime_trot
start_pose: lying
duration: 66.0
commands:
  - {t: 0.0, mode: stand, height: 0.28}
  - {t: 3.0, mode: locomotion, gait: trot, step_height: 0.08}
  - {t: 4.0, vx: 1.0}
  - {t: 64.0, vx: 0.0}
