# The fine-alignment problem of paper.yaml posed as min gamma with a physical performance channel:
# the problem file of the default sweep benchmark (docs/sweeps.md, "The INS benchmark"):
#     filtersynth sweep examples/ins_alignment/min_gamma.yaml --out DIR
# The plant (A, C, G, H, B, D, W, E, U1, U2, Cd, C2, X0) is paper.yaml's; what differs is the
# performance channel (B1, D1, Bf: the sensor white noise and the fault rate), its unit (k below),
# the LMI region and the objective. Units: rad, s, m/s^2.
#
# Why paper.yaml cannot be the min-gamma benchmark: its d is a scalar that enters the state
# through B1 and the measurement through D1, so the gain column L = B1 D1^+ (plus anything
# D1' annihilates) cancels d from the error dynamics, and the fault-rate input wants unbounded
# gain because no noise penalises it: min gamma has infimum about 0 at unbounded gain (notes,
# section 4). Here d is the sensor white noise, one independent unit-intensity source per
# column; every measurement carries one, so no gain removes all of d.
#
# What min gamma is here (docs/sweeps.md, "The INS benchmark", measured with CSDP): the linear
# part's optimum is the static (DC) alignment limit, in closed form (k = 1e5, rad -> 1e-5 rad):
#     k^2 [ (0.01 sg / WN)^2 + (0.1 sa / g)^2 + ((0.1 - 0.01 WD / WN) sa / g)^2 ] = 0.19236
# (azimuth from the east gyro noise through y3, the gyrocompassing limit; north and east tilt
# from the accelerometer noise). It is reached by any gain fast enough, so without a bandwidth
# bound the optimal gain is as fast as LMI (29)'s alpha dilation lets it be (poles at about
# -2/alpha): the disk region below bounds it. Theorem 1 adds its Lipschitz term, 150 to
# 210 times lambda (lambda1 = lambda2 = lambda) for this U1, and the alpha dilation above alpha 1.
description: INS fine alignment (paper.yaml's plant) with sensor white noise in d, for min gamma

constants:
  g: 9.801609
  Om: 7.292115e-5
  lat: 39.9*deg
  WN: Om*cos(lat)
  WD: Om*sin(lat)
  tg: 3600
  ta: 1800
  r: pi/18
  # Sensor white noise as densities: the simulator's per-sample 0.05 deg/h and 50 ug at 100 Hz
  # (models/ins_simulator.hpp, gyro_white_sigma and accel_white_sigma; the measurement_noise of
  # tuned.yaml's H2 channel) divided by sqrt(100 Hz).
  sg: 0.05*deg/h/sqrt(100)       # gyro, rad/s sqrt(s) (angle random walk 8.3e-5 deg/sqrt(h))
  sa: 50*ug/sqrt(100)            # accelerometer, m/s^2 sqrt(s)
  # The fault's rate of change: a random walk of (1 deg/h)^2 / 10 per s (paper.yaml's H2
  # state_noise on the fault state before tuned.yaml). The fault state is expressed in units of
  # k sf (Bf = k sf e_3), so the fault-rate input of dbar = [d; d/dt wf] is scaled like the noise.
  sf: 1*deg/h/sqrt(10)
  # The unit of gamma: every column of dbar carries the factor k, so gamma is the squared L2 gain
  # from unit-intensity noise to z_d with z_d in 1e-5 rad (the paper's tables' unit). This is an
  # exact rescaling of dbar (gamma scales by k^2; P1, P2, the gain and lambda do not change). With
  # k = 1 gamma is about 4e-11, below the absolute level at which the solvers' relative gap tests
  # (|p - d| / (1 + |p| + |d|) < 1e-8 in CSDP) mean anything: CSDP then stopped at 3e-8 to 2e-5
  # depending on the (exactly equivalent) state units, and the default back-end at 1.9e-4.
  k: 1e5

plant:
  A: [[0, -WD, 0], [WD, 0, WN], [0, -WN, 0]]
  C: [[0, g, 0], [-g, 0, 0], [WD, 0, WN]]
  G: {scaled: [WN, {diag: [1, 1, -1]}]}
  H: {scaled: [WN, {diag: [0, 0, 1]}]}
  B: {blocks: [[{identity: 3}, {zeros: [3, 2]}]]}
  D: [[0, 0, 0, 1, 0], [0, 0, 0, 0, 1], [0, 1, 0, 0, 0]]
  W: {diag: [-1/tg, -1/tg, -1/tg, -1/ta, -1/ta]}
  E: {diag: [0.0001*arcsec, 0.0001*arcsec, 0.0001*arcsec, 1e-7*g, 1e-7*g]}
  # d = [n_gN, n_gE, n_gD, n_aN, n_aE], unit-intensity white noise. A gyro's noise enters its
  # angle like its drift (B = [I 0]: phi' gets +eps); the east gyro's also enters y3 = w_E like
  # eps_E (D row 3), so that column appears in B1 and D1 at once (the filter may partly cancel it,
  # as it can cancel eps_E's effect). The accelerometer noise enters f_N and f_E like nabla_N and
  # nabla_E (D rows 1, 2) and not the angle dynamics (the model has no velocity states).
  # y3 is exactly phi_E' (C row 3 = A row 2 plus eps_E), noise included, so the gain column
  # L e_3 = e_2 cancels n_gE from phi_E; what n_gE costs is the azimuth read from y3 (above).
  B1: [[k*sg, 0, 0, 0, 0], [0, k*sg, 0, 0, 0], [0, 0, k*sg, 0, 0]]
  D1: [[0, 0, 0, k*sa, 0], [0, 0, 0, 0, k*sa], [0, k*sg, 0, 0, 0]]
  # One fault channel, on the down gyro (Table 1, first row), in units of k sf (above).
  Bf: [[0], [0], [k*sf]]
  Df: [[0], [0], [0]]
  U1: [[0, 0, r], [0, 0, r^2/2], [r, r^2/2, (18*pi + pi^2)/324]]
  U2: [[0, 0, 0], [0, 0, 0], [0, 0, r^2/2]]
  # z_d: the paper's weights on the angle errors (rad; k above sets gamma's unit). Scaling Cd
  # instead would not be exact at fixed lambda (lambda U1'U1 sits beside Cd'Cd in LMI (29)).
  Cd: [[0.1, 0.1, 0.01, 0, 0, 0, 0, 0]]
  C2: [[1e-6*g, 1e-6*g, 1e-5*g, 0.01*deg, 0.01*deg, 0.01*deg, 0.1*deg, 0.1*deg]]
  X0: [0.5*deg, 0.5*deg, 5*deg, 0, 0, 0, 0, 0]

supply:
  setting: hinf

# alpha 0.1, lambda 1e-3: the low corner of the default sweep grid, where gamma is smallest
# (gamma grows about linearly with lambda, and with alpha above 1).
tuning:
  alpha: 0.1
  lambda1: 0.001
  lambda2: 0.001

# The bandwidth bound: every error pole in the disk |z + 1| < 1 (so |z| < 2 1/s; the shipped
# design, tuned.yaml, has its poles at 0.045 to 0.3 1/s; 2 1/s is 50 samples per time constant at
# the simulator's 100 Hz). Without it the optimal gain is as fast as the alpha dilation allows
# (fastest pole -40 1/s at alpha 0.05), for 1.6 % less gamma (CSDP, alpha 0.1, lambda 1e-3:
# 0.3953 without, 0.4015 with). epsilon 0.1: the region's dilation scalar (docs/regions_h2.md,
# eps < 1 / (|c| + r) = 0.5), fixed so that it does not follow alpha over the sweep grid.
region:
  type: disk
  center: -1
  radius: 1
  epsilon: 0.1

objective:
  type: gamma

units:
  state: [1, 1, 1, 0.05*deg/h, 0.05*deg/h, 0.05*deg/h, 4.9e-4, 4.9e-4, 1]
  output: [4.9e-4, 4.9e-4, 0.05*deg/h]
  settle_states: [0, 1, 2]

nonlinearity:
  g: ["x3^2/2 - x3^4/24", "-x3^3/6 + x3^5/120", "x1*(x3 - x3^3/6 + x3^5/120) + x2*(-x3^2/2 + x3^4/24)"]
  h: ["0", "0", "-x3^3/6 + x3^5/120"]
  region: [r, r, r]
