duration: 10.0
commands:
  - {t: 0.0, mode: stand}
pushes:
  - {t: 5.0, fy: 50, duration: 100}
