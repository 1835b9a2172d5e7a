# above the A1 motor torque limit (33.5 N m)
gains:
  torque_limit: 1000
