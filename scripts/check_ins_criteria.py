#!/usr/bin/env python3
"""Checks the INS design criteria of issue 12 (item 4) from ins_alignment's tables.json.

Usage: scripts/check_ins_criteria.py DIR/tables.json [--strict]

Prints one line per criterion: the measured value, the threshold, PASS / FAIL (INFO: a figure
shown for context, not a criterion), or LIMIT where the
issue itself accepts a physical limit (a level-accelerometer fault: tilt and bias cannot be told
apart at a stationary base, so the faulty level channel is compared with its static limit, which
tables.json carries as `static_limit`). Nothing here is a stored result: every figure is read
from the file. Exit status: 0, or 1 with --strict when a criterion fails; 2 on a bad file.

The thresholds are the issue's (issue 12, "What to deliver", item 4):
- level angles: ADFT level STD <= the paper-tuned UKF's in gyro_z, accel_z and fault_free, and
  <= 1.5 x the Kalman stand-in's there;
- azimuth: ADFT azimuth STD and RMS < the paper-tuned UKF's in the four fault scenarios; over the
  last 60 s of the fault-free run the azimuth RMS <= 1.3 x the static limit eps_E / (Omega cos L);
- fault estimate: in gyro_z the down-gyro fault estimate within 10 % of the injected fault
  (beside it, a LIMIT line when tables.json carries `gyro_z.fault_estimate_limit` and the
  optimal estimator's standard error of the seed mean on the first-order model, the model class
  of filter (21), exceeds that 10 %: the east gyro drift's wander hides the fault, docs/ins.md;
  INFO when it is within reach; an INFO line with the second-order y3 term modelled);
- sensor errors: at least one sensor-error state has a non-zero gain row (estimated, not left
  open-loop; tables.json design.used.sensor_error_modes, which also counts the modes moved off
  their open-loop rates: an INFO line, since a drift estimated only through its observable sum
  with the fault state keeps its unobservable pole).
"""
import json
import sys

LEVEL_SCENARIOS = ("gyro_z", "accel_z", "fault_free")
FAULT_SCENARIOS = ("gyro_z", "accel_x", "accel_y", "accel_z")
AXES = ("level x", "level y", "azimuth")
STANDIN_FACTOR = 1.5
STATIC_FACTOR = 1.3
FAULT_TOLERANCE = 0.10


def criteria(tables):
    """Returns a list of (name, measured, threshold, verdict) with verdict PASS, FAIL or LIMIT."""
    rows = []

    def add(name, measured, threshold, ok):
        rows.append((name, measured, threshold, "PASS" if ok else "FAIL"))

    for sc in LEVEL_SCENARIOS:
        t = tables[sc]
        for i in (0, 1):
            a, u, s = t["adft"]["std"][i], t["ukf"]["std"][i], t["adft_kalman_standin"]["std"][i]
            add(f"{sc}: {AXES[i]} STD <= UKF (paper tuning)", a, u, a <= u)
            add(f"{sc}: {AXES[i]} STD <= {STANDIN_FACTOR} x Kalman stand-in", a,
                STANDIN_FACTOR * s, a <= STANDIN_FACTOR * s)
    for sc in FAULT_SCENARIOS:
        t = tables[sc]
        for metric in ("std", "rms"):
            a, u = t["adft"][metric][2], t["ukf"][metric][2]
            add(f"{sc}: azimuth {metric.upper()} < UKF (paper tuning)", a, u, a < u)
    ff = tables["fault_free"]["adft"]
    lim = STATIC_FACTOR * ff["static_limit_rms"]
    add(f"fault_free: final azimuth RMS (last 60 s) <= {STATIC_FACTOR} x static limit",
        ff["final_azimuth_rms"], lim, ff["final_azimuth_rms"] <= lim)
    fe = tables["gyro_z"]["adft"]["fault_estimate"]
    err = abs(fe["estimate"] - fe["injected"]) / abs(fe["injected"])
    add("gyro_z: |fault estimate - injected| / |injected| (250-300 s)", err, FAULT_TOLERANCE,
        err <= FAULT_TOLERANCE)
    fl = tables["gyro_z"].get("fault_estimate_limit")
    if fl:
        rel = fl["std_mean_of_seeds"] / abs(fe["injected"])
        rows.append((f"gyro_z: optimal estimator's STD of the {fl['seeds']}-seed mean / |injected|"
                     " (first-order model)", rel, FAULT_TOLERANCE,
                     "INFO" if rel <= FAULT_TOLERANCE else "LIMIT"))
        so = fl.get("second_order")
        if so:
            rows.append(("gyro_z: the same with the second-order y3 term phi_N eps_D",
                         so["std_mean_of_seeds"] / abs(fe["injected"]), FAULT_TOLERANCE, "INFO"))
    modes = tables["design"]["used"]["sensor_error_modes"]
    est = modes["states_with_gain"]
    add(f"sensor errors: states with a gain row ({', '.join(est) or 'none'})", len(est), 1,
        len(est) >= 1)
    rows.append((f"sensor errors: modes moved off their open-loop rates (of {modes['modes']})",
                 modes["estimated"], 1, "INFO"))
    for sc in FAULT_SCENARIOS:
        lim = tables[sc].get("static_limit")
        if lim:
            i = lim["axis"]
            rows.append((f"{sc}: {AXES[i]} STD vs its static limit (unreachable: b/g)",
                         tables[sc]["adft"]["std"][i], lim["std"], "LIMIT"))
    return rows


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    try:
        with open(argv[1]) as f:
            tables = json.load(f)
        rows = criteria(tables)
    except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
        print(f"check_ins_criteria: error: {argv[1]}: {e!r}", file=sys.stderr)
        return 2
    width = max(len(r[0]) for r in rows)
    failed = 0
    for name, measured, threshold, verdict in rows:
        print(f"{name:<{width}}  {measured:12.5g}  {threshold:12.5g}  {verdict}")
        failed += verdict == "FAIL"
    print(f"{failed} of {len(rows)} lines fail (the others pass, are physical limits or INFO)")
    return 1 if failed and "--strict" in argv else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
