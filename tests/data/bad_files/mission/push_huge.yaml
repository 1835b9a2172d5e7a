duration: 10.0
commands:
  - {t: 0.0, mode: stand}
pushes:
  - {t: 5.0, fy: 1.0e9, duration: 0.1}
