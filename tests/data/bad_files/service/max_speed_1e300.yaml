# a plausibility bound that bounds nothing
state_check:
  max_speed: 1.0e300
