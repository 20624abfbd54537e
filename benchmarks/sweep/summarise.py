#!/usr/bin/env python3
"""Summarises a sweep.csv (docs/sweeps.md, "The INS benchmark"): per setting the statuses, the
usable points, the minimised gamma and where it lies, the spread of gamma and of ||G||_inf^2;
per (alpha, lambda) point the ordering of the settings and the chord bound
gamma(theta) <= theta gamma(hinf) + (1 - theta) gamma(passive); and the times. With a second
sweep.csv of the same plan (e.g. the same sweep run with `--solver csdp`, the reference), it also
prints per setting how far this sweep's gamma lies from the reference's at the points usable in
both.

Usage: summarise.py DIR/sweep.csv [REFERENCE_DIR/sweep.csv]
"""
import collections
import csv
import statistics
import sys


def usable_gammas(rows):
    """{(plant, setting, theta, alpha, lambda): gamma} of the usable rows."""
    return {(r["plant"], r["setting"], r["theta"], r["alpha"], r["lambda"]): float(r["gamma"])
            for r in rows if r["usable"] == "1"}


def compare(rows, reference_path):
    """Per setting: the relative difference of gamma against the reference sweep's."""
    mine, ref = usable_gammas(rows), usable_gammas(list(csv.DictReader(open(reference_path))))
    by_setting = collections.defaultdict(list)
    for key, g in mine.items():
        if key in ref:
            by_setting[(key[1], key[2])].append((g - ref[key]) / ref[key])
    for (name, theta), d in sorted(by_setting.items()):
        print(f"{name}(theta={float(theta):g}) against the reference: {len(d)} points usable in "
              f"both; gamma / reference - 1 from {min(d):.2g} to {max(d):.2g} "
              f"(median {statistics.median(d):.2g}, |.| < 1e-3 at "
              f"{sum(abs(x) < 1e-3 for x in d)})")


def main(path, reference_path=None):
    rows = list(csv.DictReader(open(path)))
    by_setting = collections.defaultdict(list)
    for r in rows:
        by_setting[(r["setting"], float(r["theta"]))].append(r)
    gamma = {}
    for r in rows:
        if r["usable"] == "1":
            gamma[(r["plant"], r["setting"], r["alpha"], r["lambda"])] = float(r["gamma"])
    for (name, theta), rs in by_setting.items():
        usable = [r for r in rs if r["usable"] == "1"]
        statuses = collections.Counter(r["status"] for r in rs)
        print(f"{name}(theta={theta:g}): {len(usable)} of {len(rs)} usable; statuses "
              + ", ".join(f"{n} {s}" for s, n in sorted(statuses.items())))
        if not usable:
            continue
        best = min(usable, key=lambda r: float(r["gamma"]))
        g = [float(r["gamma"]) for r in usable]
        h = [float(r["hinf_squared"]) for r in usable if r["hinf_squared"] not in ("", "nan")]
        print(f"  min gamma {float(best['gamma']):.3g} at alpha {float(best['alpha']):.3g}, "
              f"lambda {float(best['lambda']):.3g} ({best['status']}); gamma over the grid "
              f"{min(g):.2g} .. {max(g):.2g}; median ||G||inf^2 {statistics.median(h):.2g}")
        if name == "hinf" and h:
            ratio = sorted(float(r["gamma"]) / float(r["hinf_squared"]) for r in usable)
            print(f"  gamma / ||G||inf^2: {ratio[0]:.3g} .. {ratio[-1]:.3g} "
                  f"(median {statistics.median(ratio):.3g})")
    keys = {(p, a, l) for (p, s, a, l) in gamma}
    for (name, theta) in by_setting:
        if name != "dissipative":
            continue
        n = below = ordered = 0
        for (p, a, l) in keys:
            try:
                gh, gp = gamma[(p, "hinf", a, l)], gamma[(p, "passive", a, l)]
                gd = gamma[(p, name, a, l)]
            except KeyError:
                continue
            n += 1
            below += gd <= (theta * gh + (1 - theta) * gp) * (1 + 1e-9)
            ordered += gh < gd < gp
        print(f"dissipative(theta={theta:g}): at or below the chord at {below} of {n} points; "
              f"hinf < dissipative < passive at {ordered} of {n}")
    sec = [float(r["seconds"]) for r in rows if r["seconds"] not in ("", "nan")]
    wall = [float(r["wall_seconds"]) for r in rows if r["wall_seconds"] not in ("", "nan")]
    if sec:
        print(f"solver seconds per point: mean {statistics.mean(sec):.2f}, max {max(sec):.2f}; "
              f"child wall seconds: mean {statistics.mean(wall):.2f}, max {max(wall):.2f}")
    if reference_path:
        compare(rows, reference_path)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
