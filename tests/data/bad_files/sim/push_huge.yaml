# a push of 1e9 N (before: passed on to the plant)
rate: 500
pushes:
  - {t: 1.0, fy: 1.0e9, duration: 0.1}
