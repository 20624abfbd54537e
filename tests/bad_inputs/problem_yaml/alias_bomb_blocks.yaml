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
plant:
  A: [[-1, 0.5], [0, -2]]
  C: [[1, 0], [0, 1]]
  B: [[1], [0]]
  D: [[0], [1]]
  W: *m13
  Bf: [[0], [1]]
  Df: [[0], [0]]
  Cd: [[1, 0, 0, 0]]
  X0: [1, 0, 0, 0]
supply:
  setting: hinf
tuning:
  alpha: 1
  lambda1: 0.1
  lambda2: 0.1
