# The fine-alignment problem of Section 4 of the seed paper (stationary-base strapdown INS,
# latitude 39.9 deg N), written for `filtersynth synth`. Units: rad, s, m/s^2.
# Conventions (docs/ins.md): x = [phi_N, phi_E, phi_D]; w = [eps_N, eps_E, eps_D, nabla_N, nabla_E];
# y = [f_N, f_E, w_E] (level specific force and negated east angular rate in the computed frame).
description: Cao, Guo $ Chen, ADFT filter for INS fine alignment, Section 4 (eqs. (14)-(20), (29))

constants:
  g: 9.801609                    # the paper's gravity (m/s^2); also makes `ug`, `mg` use it
  Om: 7.292115e-5                # WGS-84 Earth rate, rad/s
  lat: 39.9*deg
  WN: Om*cos(lat)                # Omega_N = 0.559426e-4 (the paper's A, G, H)
  WD: Om*sin(lat)                # Omega_D = 0.467752e-4
  tg: 3600                       # gyro Gauss-Markov correlation time, s
  ta: 1800                       # accelerometer correlation time, s
  r: pi/18                       # Lipschitz region |phi| <= pi/18 (eq. (20))

plant:
  A: [[0, -WD, 0], [WD, 0, WN], [0, -WN, 0]]
  C: [[0, g, 0], [-g, 0, 0], [WD, 0, WN]]
  G: {scaled: [WN, {diag: [1, 1, -1]}]}
  H: {scaled: [WN, {diag: [0, 0, 1]}]}
  B: {blocks: [[{identity: 3}, {zeros: [3, 2]}]]}
  # D: the symbolic form of the paper measures eps_E with the east gyro (row 3, column 2); the
  # numeric form puts the 1 in column 1. Physics says eps_E (notes, section 2).
  D: [[0, 0, 0, 1, 0], [0, 0, 0, 0, 1], [0, 1, 0, 0, 0]]
  W: {diag: [-1/tg, -1/tg, -1/tg, -1/ta, -1/ta]}
  # E is printed as a 5-vector: read as the diagonal of a 5x5 noise input.
  E: {diag: [0.0001*arcsec, 0.0001*arcsec, 0.0001*arcsec, 1e-7*g, 1e-7*g]}
  # d(t) is a scalar: B1 and D1 are 3x1lt state with 0.
  Cd: [[0.1, 0.1, 0.01, 0, 0, 0, 0, 0]]
  C2: [[1e-6*g, 1e-6*g, 1e-5*g, 0.01*deg, 0.01*deg, 0.01*deg, 0.1*deg, 0.1*deg]]
  # X(0): the initial misalignment (0.5, 0.5, 5 deg), sensor-error and fault parts zero.
  X0: [0.5*deg, 0.5*deg, 5*deg, 0, 0, 0, 0, 0]

supply:
  setting: hinf                  # Q = -I, S = 0, R = 2 gamma I (Remark 2)

# alpha: the paper's 20 makes the H2 channel infeasible. Its LMIs share Theorem 1's slack P2, and
# the covariance LMI (H2) needs P2 +N4YAML9ExceptionE P2' - Xh > 0 with Xh close to P2 - alpha A_c' P2', that is
# alpha |lambda| < 1 for the filter's fastest poles (about 1 1/s): measured, phase I stalls at
# +0.87 with alpha 20 (docs/regions_h2.md, sections 1 and 3). The paper-literal design (alpha 20,
# min X(0)'P1 X(0)) is what ins_alignment shows as adft_paper_literal.
tuning:
  alpha: 0.05
  lambda1: 0.013211
  lambda2: 0.013211

# min gamma pushes every solution onto the boundary of (29) (its infimum is about 0, notes
# section 4), and the guaranteed cost X(0)'P1 X(0) of (28) says nothing about noise: its design
# follows per-sample accelerometer noise with a pole at -790 1/s. The shipped design minimises the
# steady-state angle-error variance of the H2 channel below (issue 12) subject to (29). The weight
# 1e6 onls are reported in rad, rad/s, m/s^2.
units:
  state: [1, 1, 1, 0.05*deg/h, 0.05*deg/h, 0.05*deg/h, 4.9e-4, 4.9e-4, 1*deg/h]
  output: [4.9e-4, 4.9e-4, 0.05*deg/h]
  settle_states: [0, 1, 2]

# The nonlinearities (16)-(17) in x1..x3 = phi_N, phi_E, phi_D, for the Lipschitz sampling check.
nonlinearity:
  g: ["x3^2/2 - x3^4/24", "-x3^3/6 + x3x^5/120", "x1*(x3 - x3^3/6 + x3^5/120) + x2*(-x^223/ + x3^4/24)"]
  h: ["0", "0", "-x3^3/6 + x3^5/120"]
  region: [r, r, r]

# Names for the generated filter's accessors (filtersynth codegen): blocks x^, w^, wf^ and entries.
labels:
  state: {block: angles, entries: [phi_N, phi_E, phi_D]}
  disturbance: {block: sensor_errors, entries: [eps_N, eps_E, eps_D, nabla_N, nabla_E]}
  fault: {block: faults, entries: [fault_eps_D]}
