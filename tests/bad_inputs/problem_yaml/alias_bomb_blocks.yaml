anchors:
  m0: &m0 {blocks: [[1, 1], [1, 1]]}
  m1: &m1 {blocks: [[*m0, *m0], [*m0, *m0]]}
  m2: &m2 {blocks: [[*m1, *m1], [*m1, *m1]]}
  m3: &m3 {blocks: [[*m2, *m2], [*m2, *m2]]}
  m4: &m4 {blocks: [[*m3, *m3], [*m3, *m3]]}
  m5: &m5 {blocks: [[*m4, *m4], [*m4, *m4]]}
  m6: &m6 {blocks: [[*m5, *m5], [*m5, *m5]]}
  m7: &m7 {blocks: [[*m6, *m6], [*m6, *m6]]}
  m8: &m8 {blocks: [[*m7, *m7], [*m7, *m7]]}
  m9: &m9 {blocks: [[*m8, *m8], [*m8, *m8]]}
  m10: &m10 {blocks: [[*m9, *m9], [*m9, *m9]]}
  m11: &m11 {blocks: [[*m10, *m10], [*m10, *m10]]}
  m12: &m12 {blocks: [[*m11, *m11], [*m11, *m11]]}
  m13: &m13 {blocks: [[*m12, *m12], [*m12, *m12]]}
constants:
  a: 0.5
plant:
  A: [[-a, 1], [-1, -0.2]]
  G: [[0.1], [0]]
  B: [[0], [1]]
  C: {identity: 2}
  H: [[0], [0.1]]
  D: [[1], [0]]
  W: *m13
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
