plant:
supply:
  setting: hinf
tuning:
  alpha: 0.5
  lambda1: 1
  lambda2: 1
