plant:
  A: [[-1, 0.5], [0, -2]]
  C: [[1, 0], [0, 1]]
  B: [[1], [0]]
  D: [[0], [1]]
  W: [[-0.5]]
  Bf: [[0], [1]]
  Df: [[0], [0]]
  Cd: [[1, 0, 0, 0]]
  X0: [1, 0, 0, 0]
supply:
  setting: dissipative
  theta: -0.5
tuning:
  alpha: 1
  lambda1: 0.1
  lambda2: 0.1
