# A first-order plant whose minimised gamma is known in closed form for every supply setting
# (tests/sweep_test.cpp, Sweep.MinimisedGammaMatchesTheClosedForms, derives them):
#   x' = -x + d1,   y = x + 2 d2,   z_d = -e   (e = x - x^, no sensor-error or fault states).
# d = (d1, d2): process noise and independent measurement noise, so no finite gain cancels d
# (with a scalar d entering both, l = B1/D1 would make gamma 0).
# The file's own objective is the guaranteed cost X(0)'P1 X(0), so `--objective file` does not
# minimise gamma.
plant:
  A: [[-1]]
  C: [[1]]
  G: [[0]]                       # no nonlinearity: (29) needs the blocks, zero ones do
  H: [[0]]
  U1: [[0]]
  U2: [[0]]
  B1: [[1, 0]]
  D1: [[0, 2]]
  Cd: [[-1]]
  # (29) always carries the guaranteed-cost term C2'C2 beside the supply rate, so gamma certifies
  # -theta |z_d|^2 - |C2 e|^2 + ... >= 0. C2 = 1 would shift every optimum (hinf to 1.6); this
  # C2 moves them by about 1e-6 relative and keeps the file's cost objective well posed.
  C2: [[0.001]]
  X0: [1]
supply: {setting: hinf}
tuning: {alpha: 0.01, lambda1: 1, lambda2: 1}
objective: {type: cost}
