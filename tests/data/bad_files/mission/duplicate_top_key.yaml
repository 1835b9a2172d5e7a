duration: 10.0
duration: 20.0
commands:
  - {t: 0.0, mode: stand}
