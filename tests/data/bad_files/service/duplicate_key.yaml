# duplicate key: before, the last one won
gains:
  damp_kd: 2.0
  damp_kd: 3.0
