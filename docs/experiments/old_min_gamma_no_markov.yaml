# REPRODUCER, not a benchmark (docs/solver.md, "Cost normalisation"): the stop-12 min_gamma.yaml
# without its Markov states, whose min gamma (2.17e-10) is far below 1. Before stop 14 the CSDP
# back-end called it solved at 3.69e-9 / 2.30e-9 / 5.07e-9 depending on units.state. The comments
# below are that old file's.
# The fine-alignment problem of paper.yaml posed as min gamma with a physical performance channel:
# the problem file of the default sweep benchmark (docs/sweeps.md, "The INS benchmark"):
#     filtersynth sweep examples/ins_alignment/min_gamma.yaml --out DIR
# The plant (A, C, G, H, B, D, W, E, U1, U2) is paper.yaml's; what differs is the performance
# channel (B1, D1, Bf, Cd) and the objective. Units: rad, s, m/s^2.
#
# Why paper.yaml cannot be the min-gamma benchmark: its d is a scalar that enters the state
# through B1 and the measurement through D1, so the gain column L = B1 D1^+ (plus anything
# D1' annihilates) cancels d from the error dynamics, and the fault-rate input wants unbounded
# gain because no noise penalises it: min gamma has infimum about 0 at unbounded gain (notes,
# section 4). Here d is the sensor white noise, one independent unit-intensity source per
# column, so a large gain amplifies noise and min gamma is finite.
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
  # Sensor white noise as densities (the per-sample 50 ug and 0.05 deg/h of the simulator at
  # 100 Hz, the measurement_noise of paper.yaml's H2 channel): sigma_sample / sqrt(100 Hz).
  sg: 0.05*deg/h/sqrt(100)       # gyro, rad/s sqrt(s) (angle random walk 8.3e-5 deg/sqrt(h))
  sa: 50*ug/sqrt(100)            # accelerometer, m/s^2 sqrt(s)
  # The fault's rate of change: a random walk of (1 deg/h)^2 / 10 per s (paper.yaml's H2
  # state_noise on the fault state). The fault state is expressed in units of sf (Bf = sf e_3),
  # so the fault-rate input of dbar = [d; d/dt wf] has unit intensity like the noise columns.
  sf: 1*deg/h/sqrt(10)

plant:
  A: [[0, -WD, 0], [WD, 0, WN], [0, -WN, 0]]
  C: [[0, g, 0], [-g, 0, 0], [WD, 0, WN]]
  G: {scaled: [WN, {diag: [1, 1, -1]}]}
  H: {scaled: [WN, {diag: [0, 0, 1]}]}
  # d = [n_gN, n_gE, n_gD, n_aN, n_aE], unit-intensity white noise. A gyro's noise enters its
  # angle like its drift (B = [I 0]: phi' gets +eps); the east gyro's also enters y3 = w_E like
  # eps_E (D row 3), so that column appears in B1 and D1 at once (the filter may partly cancel it,
  # as it can cancel eps_E's effect). The accelerometer noise enters f_N and f_E like nabla_N and
  # nabla_E (D rows 1, 2) and not the angle dynamics (the model has no velocity states).
  B1: [[sg, 0, 0, 0, 0], [0, sg, 0, 0, 0], [0, 0, sg, 0, 0]]
  D1: [[0, 0, 0, sa, 0], [0, 0, 0, 0, sa], [0, sg, 0, 0, 0]]
  # One fault channel, on the down gyro (Table 1, first row), in units of sf (above).
  Bf: [[0], [0], [sf]]
  Df: [[0], [0], [0]]
  U1: [[0, 0, r], [0, 0, r^2/2], [r, r^2/2, (18*pi + pi^2)/324]]
  U2: [[0, 0, 0], [0, 0, 0], [0, 0, r^2/2]]
  # z_d: the paper's weights on the angle errors (rad). Cd scaled by 1e5 (angles in 1e-5 rad, the
  # tables' unit: gamma 1e10 times larger, O(1)) made phase I fail (Ipopt: Invalid_Number_Detected)
  # with solver angle units 1 or 1e-5, so gamma stays O(1e-8..1e-4). The fault state's unit below
  # is 1 (a fault of 1 deg/h is 3.2 units of sf).
  Cd: [[0.1, 0.1, 0.01, 0]]
  C2: [[1e-6*g, 1e-6*g, 1e-5*g, 0]]
  X0: [0.5*deg, 0.5*deg, 5*deg, 0]

supply:
  setting: hinf

tuning:
  alpha: 0.05
  lambda1: 0.013211
  lambda2: 0.013211

objective:
  type: gamma

units:
  state: [1, 1, 1, 1]
  output: [4.9e-4, 4.9e-4, 0.05*deg/h]
  settle_states: [0, 1, 2]

nonlinearity:
  g: ["x3^2/2 - x3^4/24", "-x3^3/6 + x3^5/120", "x1*(x3 - x3^3/6 + x3^5/120) + x2*(-x3^2/2 + x3^4/24)"]
  h: ["0", "0", "-x3^3/6 + x3^5/120"]
  region: [r, r, r]
