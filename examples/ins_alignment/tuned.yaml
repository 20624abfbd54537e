# The shipped INS design (issue 12 item 4): the fine-alignment problem of paper.yaml with an H2
# channel tuned to the simulator's noise and to what a stationary base can observe. The plant,
# Theorem 1's tuning and the objective are paper.yaml's; the h2 section differs (its comments give
# the reasons), and so does the performance channel: tuned.yaml keeps the paper's printed scalar d
# (B1, D1) and no region, while paper.yaml carries the sensor-noise channel and the disk region
# since stop 20 (docs/sweeps.md, "The INS benchmark"). gamma carries weight 0 here. ins_alignment shows it as `adft`, beside the paper-literal design
# (`adft_paper_literal`), and scripts/main.sh ships it through codegen and deploy.
# The fine-alignment problem of Section 4 of the seed paper (stationary-base strapdown INS,
# latitude 39.9 deg N), written for `filtersynth synth`. Units: rad, s, m/s^2.
# Conventions (docs/ins.md): x = [phi_N, phi_E, phi_D]; w = [eps_N, eps_E, eps_D, nabla_N, nabla_E];
# y = [f_N, f_E, w_E] (level specific force and negated east angular rate in the computed frame).
description: Cao, Guo & Chen, ADFT filter for INS fine alignment, Section 4, with the tuned H2 channel (issue 12)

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
  # d(t) is a scalar: B1 and D1 are 3x1 (notes, section 2).
  B1: [[0.01*arcsec], [0.01*arcsec], [0.1*arcsec]]
  D1: [[1e-5*g], [1e-5*g], [0.1*arcsec]]
  # One fault channel per design: the printed Lbar is 9x3, so X = [x (3); w (5); wf (1)]. With all
  # five channels the fault integrators are unobservable and (29) is infeasible. Here the fault is
  # on the down gyro (Table 1, first row): Bf = B e_3, Df = D e_3.
  Bf: [[0], [0], [1]]
  Df: [[0], [0], [0]]
  U1: [[0, 0, r], [0, 0, r^2/2], [r, r^2/2, (18*pi + pi^2)/324]]
  U2: [[0, 0, 0], [0, 0, 0], [0, 0, r^2/2]]
  # Cd and C2 are printed with 8 entries (no fault state); filtersynth pads the fault state with 0.
  Cd: [[0.1, 0.1, 0.01, 0, 0, 0, 0, 0]]
  C2: [[1e-6*g, 1e-6*g, 1e-5*g, 0.01*deg, 0.01*deg, 0.01*deg, 0.1*deg, 0.1*deg]]
  # X(0): the initial misalignment (0.5, 0.5, 5 deg), sensor-error and fault parts zero.
  X0: [0.5*deg, 0.5*deg, 5*deg, 0, 0, 0, 0, 0]

supply:
  setting: hinf                  # Q = -I, S = 0, R = 2 gamma I (Remark 2)

# alpha: the paper's 20 makes the H2 channel infeasible. Its LMIs share Theorem 1's slack P2, and
# the covariance LMI (H2) needs P2 + P2' - Xh > 0 with Xh close to P2 - alpha A_c' P2', that is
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
# 1e6 only scales the objective for the solver (with 1 it stops at a bound 1e5 times the exact
# norm; gamma and X(0)'P1 X(0) carry weight 0 and are certified as they come out).
objective:
  type: weighted
  weight_gamma: 0
  weight_cost: 0
  weight_h2: 1e6

# The H2 channel (docs/regions_h2.md, section 3), set from what the simulator injects and from what
# a stationary base can observe (issue 12 item 4; docs/ins.md has the tables and the measurements
# behind every choice, `scripts/check_ins_criteria.py` checks the criteria).
# - e_intensity (the drivers E delta of the Gauss-Markov sensor errors): the physical 2 sigma^2 /
#   tau / E^2 (0.05 deg/h, 3600 s) on the down gyro only. Its drift adds to the fault state in
#   phi_D' (Bf = B e_3), so the gain estimates their observable sum (the difference is the
#   unobservable mode at -1/3600 of the PBH report).
#   The east drift gets none: y3 = W_D phi_N + W_N phi_D + eps_E sees only W_N phi_D + eps_E, so a
#   gain that estimates eps_E moves azimuth error into it. With its physical intensity the slow
#   (phi_D, eps_E) mode at -0.0016 1/s kept 25 % of the initial 5 deg azimuth error to the end
#   of the run (fault-free final azimuth RMS 4.6 x the static limit, against 1.03 without).
#   The north drift gets none either: at its physical intensity its mode (-0.0018 1/s) is slower
#   than the run, and through the Earth-rate coupling (phi_N' = -W_D phi_E + eps_N) it carries the
#   initial misalignment into the fault estimate (0.88 deg/h still at 250 s in the linear error
#   system, against 0.09 without) and raised the accel_z level x STD from 2.31 to 2.72e-5 rad
#   (20 seeds).
#   The level accelerometer biases get none: tilt and bias are indistinguishable at a stationary
#   base (PBH: weakly observable, sigma 1.4e-12); the static limit bias / g is what is left.
# - state_noise (process noise on the states, (rad/s)^2 s and, for the fault, (rad/s)^2 / s):
#   level (0.3 deg/h)^2: level poles about -0.3 1/s, so the 0.5 deg tilt is gone by the 30th
#   second; (0.15 deg/h)^2 was too slow (fault-free level x STD 1.8e-5 rad) and (1 deg/h)^2
#   follows more accelerometer noise (1.4e-5 against 1.2e-5 for (0.6 deg/h)^2; 3 seeds each);
#   azimuth (20 deg/h)^2 (azimuth poles -0.3 1/s, so that the 5 deg initial error has settled by
#   the 30th second; (2 deg/h)^2 and (5 deg/h)^2 gave level x 1.5e-5 and azimuth RMS 500e-5 rad);
#   the fault state a random walk of (1 deg/h)^2 per s: its closed-loop pole -0.045 1/s
#   settles a fault step to 1.5 % in 100 s (the fault starts at 150 s, its estimate is read over
#   250-300 s). The old (1 deg/h)^2 / 10 left the fault loop at -0.009 1/s, too slow. The 10 %
#   criterion on the fault estimate is out of reach of any gain: the east drift's Gauss-Markov
#   wander looks like the fault in y3, and the optimal estimator's STD on the 20-seed mean is
#   0.42 deg/h (docs/ins.md, "The gyro_z fault estimate: the optimal-estimator bound"); this
#   loop's is 0.51 deg/h.
# - measurement_noise: the per-sample white noise (50 ug, 0.05 deg/h at 100 Hz) as densities.
# - output: the three angle errors, weighted 0.001 (1000 made phase I fail: the Lyapunov matrix
#   then leaves the solver's range). The Kalman-optimal gain does not depend on this weight.
# - epsilon: the dilation scalar, equal to alpha (docs/regions_h2.md: then (H1) holds wherever
#   (29) does).
h2:
  output: [[0.001, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0.001, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0.001, 0, 0, 0, 0, 0, 0]]
  e_intensity: [0, 0, 2*(0.05*deg/h)^2/tg/(0.0001*arcsec)^2, 0, 0]
  state_noise: [(0.3*deg/h)^2, (0.3*deg/h)^2, (20*deg/h)^2, 0, 0, 0, 0, 0, (1*deg/h)^2]
  measurement_noise: [(50*ug)^2/100, (50*ug)^2/100, (0.05*deg/h)^2/100]
  epsilon: 0.05

# Typical sizes of the error states and outputs: the solve runs in these units (an exact
# congruence of (29)); results are reported in rad, rad/s, m/s^2.
units:
  state: [1, 1, 1, 0.05*deg/h, 0.05*deg/h, 0.05*deg/h, 4.9e-4, 4.9e-4, 1*deg/h]
  output: [4.9e-4, 4.9e-4, 0.05*deg/h]
  settle_states: [0, 1, 2]

# The nonlinearities (16)-(17) in x1..x3 = phi_N, phi_E, phi_D, for the Lipschitz sampling check.
nonlinearity:
  g: ["x3^2/2 - x3^4/24", "-x3^3/6 + x3^5/120", "x1*(x3 - x3^3/6 + x3^5/120) + x2*(-x3^2/2 + x3^4/24)"]
  h: ["0", "0", "-x3^3/6 + x3^5/120"]
  region: [r, r, r]

# Names for the generated filter's accessors (filtersynth codegen): blocks x^, w^, wf^ and entries.
labels:
  state: {block: angles, entries: [phi_N, phi_E, phi_D]}
  disturbance: {block: sensor_errors, entries: [eps_N, eps_E, eps_D, nabla_N, nabla_E]}
  fault: {block: faults, entries: [fault_eps_D]}
