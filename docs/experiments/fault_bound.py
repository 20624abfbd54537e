#!/usr/bin/python3
"""The best any linear estimator can do for the gyro_z fault estimate (issue 12, item 4).

The simulator's own linear model of the gyro_z scenario (models/src/ins_simulator.cpp,
examples/ins_alignment/ins_experiment.cpp), written here from those sources and not from the
filters' model:
  - 100 Hz; record row k = 1..30000 (t_k = k dt) measures y_k with the attitude held at the start
    of the step (phi_{k-1}) and the sensor errors of sample k, then propagates phi over the step
    with the same gyro sample (rates held over the step);
  - gyro error = Gauss-Markov drift (0.05 deg/h, 3600 s, exact discretisation, stationary start)
    + white noise 0.05 deg/h per sample + the fault +1 deg/h on the down gyro on the samples whose
    interval midpoint lies in [150, 300) s (rows 15001..30000); the model's sign is eps = -dw^n
    (docs/ins.md), so the fault is F = -1 deg/h in eps_D;
  - accelerometer error = Gauss-Markov bias (50 ug, 1800 s) + white noise 50 ug per sample;
  - initial misalignment (0.5, 0.5, 5) deg, the same in every seed; the bound treats it as a
    zero-mean prior of that size (as the tuned UKF does) and also reports its deterministic effect;
  - y = [g phi_E + b_N, -g phi_N + b_E, W_D phi_N + W_N phi_D + eps_E] (+ white noise) to first
    order; the east-gyro white sample of y3 is the very sample that moves phi_E over the step, so
    process and measurement noise are correlated (S != 0), and the Kalman filter below carries S.

State of the truth model before row k: x_k = [phi_{k-1} (3), eps drift_k (3), b_k (N, E), F].
The optimal estimator: the time-varying Kalman filter (one-step predictor with correlated noise)
with the TRUE P0, Q, R, S and the fault as a constant state F with prior N(0, sigma_F^2) that
enters phi_D' from row 15001 on (the onset known: a lower bound for every estimator that is not
told the onset). Var(F | y_1..y_k) is data-independent, so the bound is the same for every seed.

Also computed, from the same model and the shipped gain of ins_alignment's design_shipped.json
(--design): the fixed-gain ADFT filter's fault estimate under the same noise, exactly (mean and
covariance of the joint truth/filter system, the filter's exponential-Euler step, its
nonlinear terms g, h left out), to see what the fixed gain loses against the bound.

--csv-dir DIR runs the Kalman filter on ins_simulate's CSVs DIR/gyro_z_SEED.csv (the real,
nonlinear simulator) and prints the realised fault-estimate errors per seed.

Every figure is computed twice: on the first-order model above (the paper's model class) and
with the simulator's second-order y3 terms (see Truth.C_at), linearised about the misalignment's
deterministic path, as a tilt-aware estimator would model them.

Usage: python3 docs/experiments/fault_bound.py [--design DIR/design_shipped.json]
           [--csv-dir DIR [--fault-free-dir DIR2]] [--fault-prior DEG_PER_H] [--seeds 20]
           [--fixed-gain-scan]
"""
import argparse
import glob
import json
import math
import os

import numpy as np
from scipy.linalg import expm, solve_discrete_are

DEG = math.pi / 180.0
DPH = DEG / 3600.0  # rad/s per deg/h
OM = 7.292115e-5  # WGS-84 Earth rate (models/earth.hpp)
LAT = 39.9 * DEG
DT = 0.01
K_ROWS = 30000  # 300 s at 100 Hz
ONSET_ROW = 15001  # first row whose sample midpoint (k - 0.5) dt is >= 150 s
WINDOW = (250.0, 300.0)  # the statistics window of tables.json adft.fault_estimate
IX_F = 8  # index of F in the truth state


def normal_gravity(lat):
    """Somigliana, as models/src/earth.cpp."""
    ge, k, e2 = 9.7803253359, 0.00193185265241, 6.69437999014e-3
    s2 = math.sin(lat) ** 2
    return ge * (1 + k * s2) / math.sqrt(1 - e2 * s2)


class Truth:
    """The sampled linear truth model: x_{k+1} = Phi_k x_k + w_k, y_k = C x_k + r_k,
    E w w' = Q, E r r' = R, E w r' = S."""

    def __init__(self, fault_prior=100.0 * DPH, second_order=False):
        g = normal_gravity(LAT)
        wn, wd = OM * math.cos(LAT), OM * math.sin(LAT)
        self.g, self.wn, self.wd = g, wn, wd
        A = np.array([[0, -wd, 0], [wd, 0, wn], [0, -wn, 0]])
        # phi_k = Ad phi_{k-1} + Gd eps_k, eps held over the step (exact).
        Z = np.zeros((6, 6))
        Z[:3, :3], Z[:3, 3:] = A * DT, np.eye(3) * DT
        E = expm(Z)
        Ad, Gd = E[:3, :3], E[:3, 3:]
        sg, sa = 0.05 * DPH, 50e-6 * g  # Gauss-Markov sigmas
        wg, wa = 0.05 * DPH, 50e-6 * g  # white noise per sample
        pg, pa = math.exp(-DT / 3600.0), math.exp(-DT / 1800.0)
        n = 9
        Phi = np.zeros((n, n))
        Phi[:3, :3], Phi[:3, 3:6] = Ad, Gd
        Phi[3:6, 3:6] = pg * np.eye(3)
        Phi[6:8, 6:8] = pa * np.eye(2)
        Phi[IX_F, IX_F] = 1.0
        self.Phi_off = Phi
        self.Phi_on = Phi.copy()
        self.Phi_on[:3, IX_F] = Gd[:, 2]  # F adds to eps_D from the onset on
        Q = np.zeros((n, n))
        Q[:3, :3] = wg**2 * Gd @ Gd.T
        Q[3:6, 3:6] = sg**2 * (1 - pg**2) * np.eye(3)
        Q[6:8, 6:8] = sa**2 * (1 - pa**2) * np.eye(2)
        self.Q = Q
        C = np.zeros((3, n))
        C[0, 1], C[0, 6] = g, 1.0
        C[1, 0], C[1, 7] = -g, 1.0
        C[2, 0], C[2, 2], C[2, 4] = wd, wn, 1.0
        self.C = C
        self.R = np.diag([wa**2, wa**2, wg**2])
        S = np.zeros((n, 3))
        S[:3, 2] = wg**2 * Gd[:, 1]  # the east white sample: in y3 and in phi's step
        self.S = S
        phi0 = np.array([0.5, 0.5, 5.0]) * DEG
        self.phi0 = phi0
        self.P0 = np.diag(np.r_[phi0**2, [sg**2] * 3, [sa**2] * 2, fault_prior**2])
        # Second order, y3 = -(C_b^p w~)_E also carries (phi x eps)_E = phi_N eps_D - phi_D eps_N
        # (eps with the fault): at the simulator's fixed 0.5 deg tilt the fault steps y3 by
        # phi_N F at its onset. Linearised about the misalignment's deterministic path
        # phi(t) = expm(A t) phi0 (perfect sensors), as a tilt-aware estimator would use it.
        self.second_order = second_order
        step = expm(A * DT)
        self.path = np.empty((K_ROWS + 1, 3))
        self.path[0] = phi0
        for k in range(K_ROWS):
            self.path[k + 1] = step @ self.path[k]

    def C_at(self, k):
        """The measurement matrix of row k (first order: C; second order: with the y3 terms)."""
        if not self.second_order:
            return self.C
        C = self.C.copy()
        pn, pd = self.path[k - 1][0], self.path[k - 1][2]
        C[2, 5] += pn
        C[2, 3] -= pd
        if k >= ONSET_ROW:
            C[2, IX_F] = pn
        return C

    def Phi(self, k):
        """Transition from the state before row k to the state before row k + 1."""
        return self.Phi_on if k >= ONSET_ROW else self.Phi_off

    def simulator_start(self, fault):
        """x_1 as the simulator draws it: the fixed misalignment and fault (deterministic), the
        drifts and biases from their stationary distributions. Returns (mean, covariance)."""
        m = np.zeros(9)
        m[:3] = self.phi0
        m[IX_F] = fault
        cov = self.P0.copy()
        cov[:3, :3] = 0.0
        cov[IX_F, IX_F] = 0.0
        return m, cov


def kalman_gains(tm):
    """Time-varying one-step-predictor Kalman filter with correlated noise. Returns the gains
    K_k (rows 1..K) and the error covariances P_{k+1|k} of F after row k."""
    P = tm.P0.copy()
    gains, var_f = [], np.empty(K_ROWS + 1)
    var_f[0] = P[IX_F, IX_F]
    for k in range(1, K_ROWS + 1):
        Phi, C = tm.Phi(k), tm.C_at(k)
        Sg = C @ P @ C.T + tm.R
        Kk = np.linalg.solve(Sg.T, (Phi @ P @ C.T + tm.S).T).T
        P = Phi @ P @ Phi.T + tm.Q - Kk @ Sg @ Kk.T
        P = 0.5 * (P + P.T)
        gains.append(Kk)
        var_f[k] = P[IX_F, IX_F]
    return gains, var_f


def joint_stats(tm, filt, c_est, mean0, cov0):
    """Mean and variance of the fault-estimate error e_k = c_est' s_k - F of a linear filter
    s_k = Fs_k s_{k-1} + Gs_k y_k run on the truth model from x_1 ~ (mean0, cov0), at every row,
    and the mean and variance of its average over the window. filt(k) returns (Fs_k, Gs_k)."""
    n = 9
    ns = None
    a_mean, a_cov, H = None, None, None
    e_mean, e_var = np.empty(K_ROWS + 1), np.empty(K_ROWS + 1)
    w_sum, w_var, w_n = 0.0, 0.0, 0
    for k in range(1, K_ROWS + 1):
        Fs, Gs = filt(k)
        if ns is None:
            ns = Fs.shape[0]
            a_mean = np.r_[mean0, np.zeros(ns)]  # a_0 = [x_1; s_0 = 0]
            a_cov = np.zeros((n + ns, n + ns))
            a_cov[:n, :n] = cov0
            cvec = np.zeros(n + ns)
            cvec[n:] = c_est
            cvec[IX_F] = -1.0
        Phi = tm.Phi(k)
        A = np.zeros((n + ns, n + ns))
        A[:n, :n] = Phi
        A[n:, :n] = Gs @ tm.C_at(k)
        A[n:, n:] = Fs
        Nw = np.zeros((n + ns, n + ns))
        Nw[:n, :n] = tm.Q
        Nw[:n, n:] = tm.S @ Gs.T
        Nw[n:, :n] = Nw[:n, n:].T
        Nw[n:, n:] = Gs @ tm.R @ Gs.T
        a_mean = A @ a_mean
        a_cov = A @ a_cov @ A.T + Nw
        # a_k = [x_{k+1}; s_k]; F is constant, so x_{k+1}'s F is the F of row k.
        e_mean[k] = cvec @ a_mean
        e_var[k] = cvec @ a_cov @ cvec
        t = k * DT
        if WINDOW[0] <= t <= WINDOW[1]:
            H = a_cov.copy() if H is None else A @ H + a_cov
            w_sum += e_mean[k]
            w_var += 2 * cvec @ H @ cvec - e_var[k]
            w_n += 1
    return e_mean, e_var, w_sum / w_n, w_var / w_n**2


def kalman_filter_matrices(tm, gains):
    """The predictor s_k = (Phi_k - K_k C) s_{k-1} + K_k y_k as joint_stats wants it."""
    return lambda k: (tm.Phi(k) - gains[k - 1] @ tm.C_at(k), gains[k - 1])


def adft_filter_matrices(design_path):
    """The shipped ADFT filter's linear part: s' = Abar s + Lbar (y - Cbar s), exponential Euler
    with y held over the step (filters/src/adft_filter.cpp), from design_shipped.json."""
    with open(design_path) as f:
        d = json.load(f)
    mat = lambda name: np.array(d["Lbar"] if name == "Lbar" else d["matrices"][name], dtype=float)
    Abar, Cbar, L = mat("Abar"), mat("Cbar"), mat("Lbar")
    N, p = L.shape
    Z = np.zeros((N + p, N + p))
    Z[:N, :N], Z[:N, N:] = (Abar - L @ Cbar) * DT, L * DT
    E = expm(Z)
    Fs, Gs = E[:N, :N], E[:N, N:]
    return (lambda k: (Fs, Gs)), N


def seed_cross_check(tm, gains, csv_dir, fault):
    """Runs the Kalman filter on the simulator's CSVs; returns per-seed window means (rad/s)."""
    out = []
    for path in sorted(glob.glob(os.path.join(csv_dir, "gyro_z_*.csv"))):
        Y = np.loadtxt(path, delimiter=",", skiprows=1)
        assert Y.shape[0] == K_ROWS, path
        s, acc, n = np.zeros(9), 0.0, 0
        for k in range(1, K_ROWS + 1):
            Kk = gains[k - 1]
            s = tm.Phi(k) @ s + Kk @ (Y[k - 1, 1:4] - tm.C_at(k) @ s)
            if WINDOW[0] <= Y[k - 1, 0] <= WINDOW[1]:
                acc, n = acc + s[IX_F], n + 1
        out.append((os.path.basename(path), acc / n - fault))
    return out


def report_bound(tm, seeds):
    """Prints the optimal estimator's figures; returns its gains."""
    gains, var_f = kalman_gains(tm)
    row = lambda t: int(round(t / DT))
    model = "second-order y3" if tm.second_order else "first-order (linear)"
    print(f"Optimal estimator on the {model} model (time-varying Kalman, true P0/Q/R/S, onset "
          f"known, sigma_F {math.sqrt(tm.P0[IX_F, IX_F]) / DPH:g} deg/h), fault-estimate error "
          "STD, deg/h:")
    print("  " + ", ".join(f"{t} s: {math.sqrt(var_f[row(t)]) / DPH:.4f}"
                           for t in (200, 250, 275, 300)))
    kf = kalman_filter_matrices(tm, gains)
    # Independent check of the Riccati recursion: the joint truth/filter covariance from the
    # filter's own prior must give the same error variance.
    _, ev_prior, _, wv_prior = joint_stats(tm, kf, np.eye(9)[IX_F], np.zeros(9), tm.P0)
    agree = max(abs(ev_prior[row(t)] - var_f[row(t)]) / var_f[row(t)] for t in (250, 300))
    em, ev, wm, wv = joint_stats(tm, kf, np.eye(9)[IX_F], *tm.simulator_start(-DPH))
    print(f"  250-300 s window mean: STD {math.sqrt(wv_prior) / DPH:.4f} deg/h per seed, "
          f"{math.sqrt(wv_prior / seeds) / DPH:.4f} deg/h for the {seeds}-seed mean "
          f"(from the simulator's fixed start: {math.sqrt(wv) / DPH:.4f}, deterministic error "
          f"{wm / DPH:+.2e} deg/h)")
    print(f"  joint-system variance at 250, 300 s vs the Riccati recursion: relative difference "
          f"{agree:.1e}")
    if not tm.second_order:
        # Closed form: F is the growth rate of phi_D, seen as W_N phi_D in y3 beside the east
        # drift, whose Gauss-Markov increments (density 2 sigma^2 / tau) look the same; T s
        # after the onset Var F = (2 sigma^2 / tau) / (W_N^2 T); the window mean of those
        # estimates has Var = (2 sigma^2 / tau) / W_N^2 * 2 ((T2 - T1) - T1 ln(T2 / T1)) /
        # (T2 - T1)^2.
        qe = 2 * (0.05 * DPH) ** 2 / 3600.0
        T1, T2 = WINDOW[0] - 150.0, WINDOW[1] - 150.0
        cf = [math.sqrt(qe / (tm.wn**2 * T)) / DPH for T in (T1, T2)]
        cw = math.sqrt(qe / tm.wn**2 * 2 * ((T2 - T1) - T1 * math.log(T2 / T1))) / (T2 - T1)
        print(f"  closed form (east-drift wander only): {cf[0]:.4f} at 250 s, {cf[1]:.4f} at "
              f"300 s, window mean {cw / DPH:.4f} deg/h")
    return gains


def report_adft(tm, design, seeds):
    """The shipped gain's fault estimate on the truth model tm, exactly (mean and STD)."""
    filt, _ = adft_filter_matrices(design)
    em, ev, wm, wv = joint_stats(tm, filt, np.eye(9)[8], *tm.simulator_start(-DPH))
    model = "second-order y3" if tm.second_order else "first-order"
    print(f"Fixed gain of {design} on the {model} truth (its linear part), state wf:")
    print(f"  250-300 s window mean: error {wm / DPH:+.4f} deg/h (ratio {(wm - DPH) / -DPH:.3f}),"
          f" STD {math.sqrt(wv) / DPH:.4f} deg/h per seed, {math.sqrt(wv / seeds) / DPH:.4f} "
          f"for the {seeds}-seed mean")


def report_runs(tm, gains, csv_dir, ff_dir):
    """The Kalman filter of tm on ins_simulate's runs (and the fault response against the
    fault-free runs of the same seeds, whose noise is the same)."""
    res = seed_cross_check(tm, gains, csv_dir, -DPH)
    errs = np.array([e for _, e in res])
    print(f"  on {len(res)} simulator runs ({csv_dir}): window-mean error {errs.mean() / DPH:+.4f}"
          f" deg/h (mean), spread {errs.std(ddof=1) / DPH:.4f} deg/h, per seed "
          + " ".join(f"{e / DPH:+.2f}" for e in errs))
    if ff_dir:
        ff = np.array([e for _, e in seed_cross_check(tm, gains, ff_dir, -DPH)])
        resp = (errs - ff) / -DPH  # estimate(gyro_z) - estimate(fault_free), in units of F
        print(f"  response to the fault (gyro_z minus fault_free, same seeds): {resp.mean():.3f} F"
              f" (spread {resp.std(ddof=1):.4f}); an unbiased estimator gives 1")


def fixed_gain_scan(seeds):
    """Fixed gains of filter (21)'s form (LTI, the fault a random walk, onset unknown) whose model
    carries the second-order y3 term with the simulator's fixed initial tilt written into Df (a
    designer who knew it): the steady-state Kalman gains for 3 x 3 azimuth and fault noise
    intensities, their fault estimate on the second-order truth."""
    truth = Truth(second_order=True)
    pn, pd = truth.phi0[0], truth.phi0[2]
    C = truth.C.copy()
    C[2, 5] += pn
    C[2, 3] -= pd
    C[2, IX_F] = pn
    print("Fixed gains with the tilt in Df (steady-state Kalman, second-order truth), 250-300 s:")
    for qd in (0.3, 5.0, 20.0):
        for qf in (0.1, 0.3, 1.0):
            Q = truth.Q.copy()
            Q[2, 2] += (qd * DPH) ** 2 * DT  # azimuth random walk, (deg/h)^2 s
            Q[IX_F, IX_F] = (qf * DPH) ** 2 * DT  # fault random walk, (deg/h)^2 / s
            P = solve_discrete_are(truth.Phi_on.T, C.T, Q, truth.R, s=truth.S)
            K = np.linalg.solve((C @ P @ C.T + truth.R).T, (truth.Phi_on @ P @ C.T + truth.S).T).T
            filt = lambda k: (truth.Phi_on - K @ C, K)
            _, _, wm, wv = joint_stats(truth, filt, np.eye(9)[IX_F], *truth.simulator_start(-DPH))
            print(f"  azimuth {qd:4.1f} deg/h, fault {qf:3.1f} deg/h per sqrt(s): error "
                  f"{wm / DPH:+8.3f} deg/h, STD {math.sqrt(wv) / DPH:.3f} per seed, "
                  f"{math.sqrt(wv / seeds) / DPH:.3f} on the {seeds}-seed mean")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--design", help="design_shipped.json of an ins_alignment run")
    ap.add_argument("--csv-dir", help="directory of ins_simulate CSVs gyro_z_SEED.csv")
    ap.add_argument("--fault-free-dir", help="the same seeds' fault_free runs, named gyro_z_SEED")
    ap.add_argument("--fault-prior", type=float, default=100.0,
                    help="sigma_F, deg/h (default 100: the Cramer-Rao bound given the onset)")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--fixed-gain-scan", action="store_true",
                    help="also the fixed gains with the simulator's tilt in Df (fixed_gain_scan)")
    a = ap.parse_args()
    for second in (False, True):
        tm = Truth(a.fault_prior * DPH, second_order=second)
        gains = report_bound(tm, a.seeds)
        if a.csv_dir:
            report_runs(tm, gains, a.csv_dir, a.fault_free_dir)
        if a.design:
            report_adft(tm, a.design, a.seeds)
        print()
    if a.fixed_gain_scan:
        fixed_gain_scan(a.seeds)


if __name__ == "__main__":
    main()
