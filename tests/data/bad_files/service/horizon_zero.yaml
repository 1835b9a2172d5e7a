mpc:
  mu: 0.6
  horizon_steps: 0
