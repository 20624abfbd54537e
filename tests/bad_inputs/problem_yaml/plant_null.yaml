plant:
supply:
  setting: hinf
tuning:
  alpha: 1
  lambda1: 0.1
  lambda2: 0.1
