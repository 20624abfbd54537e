#!/usr/bin/env python3
"""Tests of scripts/check_ins_criteria.py on hand-made tables.json contents whose verdicts are
known: every threshold of issue 12 item 4 is met by one file and missed, one at a time, by others.
Usage: check_ins_criteria_test.py PATH/TO/check_ins_criteria.py"""
import copy
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = sys.argv.pop(1) if len(sys.argv) > 1 else "scripts/check_ins_criteria.py"
spec = importlib.util.spec_from_file_location("check_ins_criteria", SCRIPT)
check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check)


def entry(std, rms=None):
    return {"std": list(std), "mean": [0, 0, 0], "rms": list(rms or std)}


def passing_tables():
    """Every criterion met: ADFT level 1.0 against UKF 2.0 and stand-in 1.0 (1.0 <= 1.5), azimuth
    10 against 20, final azimuth 1.2 x the static limit, fault estimate 5 % off."""
    t = {"design": {"used": {"sensor_error_modes": {"modes": 5, "estimated": 1,
                                                    "states_with_gain": ["eps_D"]}}}}
    for sc in ("gyro_z", "accel_x", "accel_y", "accel_z", "fault_free"):
        t[sc] = {"adft": entry([1.0, 1.0, 10.0]), "ukf": entry([2.0, 2.0, 20.0]),
                 "adft_kalman_standin": entry([1.0, 1.0, 5.0])}
    t["fault_free"]["adft"].update(final_azimuth_rms=1.2, static_limit_rms=1.0)
    t["gyro_z"]["adft"]["fault_estimate"] = {"estimate": -1.05, "injected": -1.0}
    t["accel_x"]["static_limit"] = {"axis": 1, "std": 1.0, "rms": 1.2}
    return t


def verdicts_with_measure(t):
    return [(m, v) for _, m, _, v in check.criteria(t)]


def verdicts(t):
    return {name: v for name, _, _, v in check.criteria(t)}


class CheckInsCriteria(unittest.TestCase):
    def test_all_pass(self):
        v = verdicts(passing_tables())
        self.assertNotIn("FAIL", v.values())
        self.assertEqual(list(v.values()).count("LIMIT"), 1)  # accel_x level y, from the file
        self.assertEqual(sum(1 for x in v.values() if x == "PASS"), 12 + 8 + 3)

    def test_each_threshold_fails_alone(self):
        cases = {
            # 1.6 > 1.5 x stand-in 1.0, still below the UKF's 2.0
            "fault_free: level x STD <= 1.5 x Kalman stand-in": ("fault_free", "adft", "std", 0, 1.6),
            "accel_z: level y STD <= UKF (paper tuning)": ("accel_z", "ukf", "std", 1, 0.9),
            "accel_y: azimuth STD < UKF (paper tuning)": ("accel_y", "ukf", "std", 2, 10.0),  # equal
            "gyro_z: azimuth RMS < UKF (paper tuning)": ("gyro_z", "adft", "rms", 2, 25.0),
        }
        for name, (sc, filt, metric, i, value) in cases.items():
            t = passing_tables()
            t[sc][filt][metric][i] = value
            v = verdicts(t)
            self.assertEqual(v[name], "FAIL", name)
            self.assertEqual(list(v.values()).count("FAIL"), 1, name)

    def test_azimuth_limit_fault_and_sensor_errors(self):
        t = passing_tables()
        t["fault_free"]["adft"]["final_azimuth_rms"] = 1.31  # > 1.3 x 1.0
        t["gyro_z"]["adft"]["fault_estimate"]["estimate"] = -0.89  # 11 % off
        t["design"]["used"]["sensor_error_modes"]["states_with_gain"] = []
        fails = [n for n, v in verdicts(t).items() if v == "FAIL"]
        self.assertEqual(len(fails), 3, fails)
        t["gyro_z"]["adft"]["fault_estimate"]["estimate"] = -1.09  # 9 % off the other way
        self.assertEqual(len([v for v in verdicts(t).values() if v == "FAIL"]), 2)

    def test_fault_estimate_limit(self):
        # The optimal estimator's standard error of the 20-seed mean, 0.42 of |injected| (the
        # figure ins_alignment writes), is a LIMIT beside the FAIL; 0.05 of it is INFO.
        t = passing_tables()
        t["gyro_z"]["adft"]["fault_estimate"]["estimate"] = -1.64
        t["gyro_z"]["fault_estimate_limit"] = {"std_mean_of_seeds": 0.42, "seeds": 20}
        rows = {name: (m, v) for name, m, _, v in check.criteria(t)}
        lim = [r for n, r in rows.items() if n.startswith("gyro_z: optimal estimator")]
        self.assertEqual(lim, [(0.42, "LIMIT")])
        self.assertEqual([v for _, v in rows.values()].count("FAIL"), 1)
        t["gyro_z"]["fault_estimate_limit"]["std_mean_of_seeds"] = 0.05
        self.assertIn((0.05, "INFO"), verdicts_with_measure(t))
        t["gyro_z"]["fault_estimate_limit"]["second_order"] = {"std_mean_of_seeds": 0.084}
        self.assertIn((0.084, "INFO"), verdicts_with_measure(t))

    def test_command_line(self):
        with tempfile.TemporaryDirectory() as d:
            good, bad = os.path.join(d, "good.json"), os.path.join(d, "bad.json")
            with open(good, "w") as f:
                json.dump(passing_tables(), f)
            t = passing_tables()
            del t["fault_free"]
            with open(bad, "w") as f:
                json.dump(t, f)
            run = lambda *a: subprocess.run([sys.executable, SCRIPT, *a], capture_output=True,
                                            text=True)
            r = run(good, "--strict")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("0 of 25 lines fail", r.stdout)
            self.assertEqual(run(bad).returncode, 2)
            failing = copy.deepcopy(passing_tables())
            failing["gyro_z"]["adft"]["rms"][2] = 99.0
            with open(good, "w") as f:
                json.dump(failing, f)
            self.assertEqual(run(good).returncode, 0)
            self.assertEqual(run(good, "--strict").returncode, 1)


if __name__ == "__main__":
    unittest.main()
