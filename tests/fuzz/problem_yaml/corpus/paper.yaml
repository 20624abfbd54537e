# The fine-alignment problem of Section 4 of the seed paper (stationary-base strapdown INS,
# latitude 39.9 deg N), written for `filtersynth synth`. Units: rad, s, m/s^2.
# Conventions (docs/ins.md): x = [phi_N, phi_E, phi_D]; w = [eps_N, eps_E, eps_D, nabla_N, nabla_E];
# y = [f_N, f_E, w_E] (level specific force and negated east angular rate in the computed frame).
description: Cao, Guo & Chen, ADFT filter for INS fine alignment, Section 4 (eqs. (14)-(20), (29))

constants:
  g: 9.801609                    # the paper's gravity (m/s^2); also makes `ug`, `mg` use it
  Om: 7.292115e-5                # WGS-84 Earth rate, rad/s
  lat: 39.9*deg
  WN: Om*cos(lat)                # Omega_N = 0.559426e-4 (the paper's A, G, H)
  WD: Om*sin(lat)                # Omega_D = 0.467752e-4
  tg: 3600                       # gyro Gauss-Markov correlation time, s
  ta: 1800                       # accelerometer correlation time, s
  r: pi/18                       # Lipschitz region |phi| <= pi/18 (eq. (20))
  # The performance channel (below: d, the fault rate, the unit k; docs/sweeps.md, "The INS
  # benchmark"). Sensor white noise as densities: the simulator's per-sample 0.05 deg/h and
  # 50 ug at 100 Hz (models/ins_simulator.hpp) divided by sqrt(100 Hz).
  sg: 0.05*deg/h/sqrt(100)       # gyro, rad/s sqrt(s) (angle random walk 8.3e-5 deg/sqrt(h))
  sa: 50*ug/sqrt(100)            # accelerometer, m/s^2 sqrt(s)
  sf: 1*deg/h/sqrt(10)           # the fault's rate of change: a random walk, rad/s per sqrt(s)
  # The unit of gamma: every column of dbar carries k, so gamma is the squared L2 gain from
  # unit-intensity noise to z_d with z_d in 1e-5 rad (the tables' unit); an exact rescaling of
  # dbar (gamma scales by k^2; P1, P2, the gain and lambda do not). With k = 1 gamma is about
  # 4e-11, below the level at which any solver's relative gap test means something.
  k: 1e5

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
  # The performance channel. The paper's d is a scalar (B1 = [0.01, 0.01, 0.1]' arcsec, D1 =
  # [1e-5 g, 1e-5 g, 0.1 arcsec]', models::ins_plant): a gain with L D1 = B1 removes it from the
  # error dynamics, and nothing penalises the gain on the fault rate, so min gamma has infimum
  # about 0 at unbounded gain (notes, section 4; issue 12 item 7). Here d is the sensor white
  # noise, one unit-intensity source per column, d = [n_gN, n_gE, n_gD, n_aN, n_aE]: a gyro's
  # noise enters its angle like its drift; the east gyro's also enters y3 = w_E like eps_E (D
  # row 3); the accelerometer noise enters f_N and f_E like nabla_N and nabla_E. Every
  # measurement carries noise, so no gain removes all of d, and min gamma is finite: at least the
  # static alignment limit 0.19236 (docs/sweeps.md).
  B1: [[k*sg, 0, 0, 0, 0], [0, k*sg, 0, 0, 0], [0, 0, k*sg, 0, 0]]
  D1: [[0, 0, 0, k*sa, 0], [0, 0, 0, 0, k*sa], [0, k*sg, 0, 0, 0]]
  # One fault channel per design: the printed Lbar is 9x3, so X = [x (3); w (5); wf (1)]. With all
  # five channels the fault integrators are unobservable and (29) is infeasible. Here the fault is
  # on the down gyro (Table 1, first row): Bf = B e_3, Df = D e_3.
  Bf: [[0], [0], [1]]
  # The fault's rate of change in dbar, wf' = Ff v with v of unit intensity: a random walk of
  # density sf, in the unit k like d. wf itself stays in rad/s (Bf = e_3).
  Ff: [[k*sf]]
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

# The bandwidth bound: every error pole in the disk |z + 1| < 1 (|z| < 2 1/s, 50 samples per
# time constant at 100 Hz). Under min gamma (the sweep) the optimum is reached by any gain fast
# enough, so without it the gain is as fast as (29)'s alpha dilation allows (fastest pole about
# -2/alpha); with it gamma is 1.6 % higher (docs/sweeps.md). epsilon 0.1: the region's dilation
# scalar (eps < 1 / (|c| + r) = 0.5, docs/regions_h2.md), fixed so that it does not follow alpha
# over the sweep grid.
region:
  type: disk
  center: -1
  radius: 1
  epsilon: 0.1

# The guaranteed cost X(0)'P1 X(0) of (28) says nothing about noise: its design follows
# per-sample accelerometer noise with a pole at -790 1/s. The shipped design minimises the
# steady-state angle-error variance of the H2 channel below (issue 12) subject to (29). The weight
# 1e6 only scales the objective for the solver (with 1 it stops at a bound 1e5 times the exact
# norm; gamma and X(0)'P1 X(0) carry weight 0 and are certified as they come out). A sweep
# minimises gamma instead (`filtersynth sweep paper.yaml`, --objective gamma by default); the H2
# channel then has neither a bound nor a weight and is reported, not imposed (docs/regions_h2.md).
objective:
  type: weighted
  weight_gamma: 0
  weight_cost: 0
  weight_h2: 1e6

# The H2 channel (docs/regions_h2.md, section 3): the noise the simulator actually injects.
# - E delta drives the gyro Gauss-Markov drifts with intensity 2 sigma^2 / tau / E^2, which
#   reproduces 0.05 deg/h (3600 s): the filter estimates the observable drift combinations
#   instead of leaving them open-loop. The level accelerometer biases get none: the PBH report
#   calls them weakly observable (sigma 1e-12; tilt and bias are indistinguishable at a
#   stationary base), and their physical intensity 2 (50 ug)^2 / 1800 moved tilt error into
#   the bias estimates (level x STD 2.7e-5 rad against 1.5e-5 without, SEEDS=5).
# - state_noise: level process noise (0.6 deg/h)^2 (rad/s)^2 s, azimuth (20 deg/h)^2, and the
#   fault state a random walk of (1 deg/h)^2 / 10 per s; chosen over (1, 1, 1) deg/h and
#   (1, 1, 5) deg/h by ins_alignment --seeds 5 (notes/h4.md has the tables).
# - measurement_noise: the per-sample white noise (50 ug, 0.05 deg/h at 100 Hz) as densities.
# - output: the three angle errors, weighted 0.001 (1000 made phase I fail: the Lyapunov matrix
#   then leaves the solver's range). The Kalman-optimal gain does not depend on this weight.
# - epsilon: the dilation scalar, equal to alpha (docs/regions_h2.md: then (H1) holds wherever
#   (29) does).
h2:
  output: [[0.001, 0, 0, 0, 0, 0, 0, 0, 0], [0, 0.001, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0.001, 0, 0, 0, 0, 0, 0]]
  e_intensity: [2*(0.05*deg/h)^2/tg/(0.0001*arcsec)^2, 2*(0.05*deg/h)^2/tg/(0.0001*arcsec)^2, 2*(0.05*deg/h)^2/tg/(0.0001*arcsec)^2, 0, 0]
  state_noise: [(0.6*deg/h)^2, (0.6*deg/h)^2, (20*deg/h)^2, 0, 0, 0, 0, 0, (1*deg/h)^2/10]
  measurement_noise: [(50*ug)^2/100, (50*ug)^2/100, (0.05*deg/h)^2/100]
  epsilon: 0.05

# Typical sizes of the error states and outputs: the solve runs in these units (an exact
# congruence of (29)); results are reported in rad, rad/s, m/s^2. The fault state's unit k sf is
# its size in the supply rate's unit (v of 1 moves it by k sf per sqrt(s)): with 1 deg/h, its
# physical size, min gamma (sweep) ended numerical-error at gamma 1e7 where this unit gives 0.40.
units:
  state: [1, 1, 1, 0.05*deg/h, 0.05*deg/h, 0.05*deg/h, 4.9e-4, 4.9e-4, k*sf]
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
