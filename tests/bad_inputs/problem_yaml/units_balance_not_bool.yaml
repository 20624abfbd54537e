constants:
  a: 0.5
plant:
  A: [[-a, 1], [-1, -0.2]]
  G: [[0.1], [0]]
  B: [[0], [1]]
  C: {identity: 2}
  H: [[0], [0.1]]
  D: [[1], [0]]
  W: [[-0.1]]
  E: [[0.1]]
  B1: [[0.2], [0.1]]
  D1: [[0.05], [0.05]]
  Bf: [[1], [0]]
  Df: [[0], [1]]
  U1: [[0.5, 0]]
  U2: [[0, 0.5]]
  Cd: [[1, 1, 0, 0]]
  C2: [[0.1, 0.1, 0.1, 0.1]]
  X0: [0.1, 0.1, 0.1, 0.1]
supply:
  setting: hinf
tuning:
  alpha: 0.5
  lambda1: 1
  lambda2: 1
units:
  balance: sometimes
