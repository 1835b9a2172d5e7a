# a gain the sim refuses (kp <= 1000): before accepted, then 751 JointCommands rejected
gains:
  stand_kp: [80, 5000, 80]
