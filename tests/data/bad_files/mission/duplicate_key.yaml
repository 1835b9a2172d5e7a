duration: 10.0
commands:
  - {t: 0.0, mode: stand}
  - {t: 3.0, mode: locomotion, vx: 0.2, vx: 0.5}
