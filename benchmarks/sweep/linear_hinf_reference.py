#!/usr/bin/env python3
"""Independent reference for the linear part of a min-gamma problem (docs/sweeps.md, "The INS
benchmark"): the smallest gamma over all observer gains L with

    ||Cd (sI - A + L C)^-1 (B - L D)||_inf^2 < gamma,

by the bounded-real lemma in P > 0, Y = P L, gamma (exact for the linear part; no Lipschitz term,
no alpha dilation), written as an SDPA file and solved by the `csdp` binary. It uses none of
filtersynth's LMI code: only the matrices Abar, Bbar1, Cbar, Dbar1, Cd and the units of a result
JSON that `filtersynth synth` wrote. Theorem 1's gamma for the same problem can only be larger.

Usage: linear_hinf_reference.py RESULT.json [--keep 0,1,2,8] [--cd-scale 1e4]
  --keep      solve for these augmented states only (e.g. without the Markov sensor errors)
  --cd-scale  scale Cd for the solve (gamma is reported unscaled); the csdp binary's stopping
              tests are relative to 1 + |objective|, so its objective must not be tiny
Prints csdp's summary and `gamma_lin = ...` (squared gain, the problem's units).
"""
import json
import os
import subprocess
import sys
import tempfile


def solver_units(js, keep, cd_scale):
    """A, B, C, D, Cd in the result's solver units (X = T Xs, y = S ys), restricted to keep."""
    m, T, S = js["matrices"], js["units"]["state"], js["units"]["output"]
    A, B, C, D, Cd = m["Abar"], m["Bbar1"], m["Cbar"], m["Dbar1"], m["Cd"]
    n, p, q = len(A), len(C), len(B[0])
    keep = keep or list(range(n))
    A = [[A[i][j] * T[j] / T[i] for j in keep] for i in keep]
    B = [[B[i][j] / T[i] for j in range(q)] for i in keep]
    C = [[C[i][j] * T[j] / S[i] for j in keep] for i in range(p)]
    D = [[D[i][j] / S[i] for j in range(q)] for i in range(p)]
    Cd = [Cd[0][j] * T[j] * cd_scale for j in keep]
    return A, B, C, D, Cd


def sdpa_lines(A, B, C, D, Cd):
    """min gamma s.t. -[sym(PA - YC), PB - YD, Cd'; *, -gamma I, 0; *, *, -I] >= 0, P >= 0."""
    n, p, q = len(A), len(C), len(B[0])
    variables = [("P", i, j) for i in range(n) for j in range(i, n)]
    variables += [("Y", i, j) for i in range(n) for j in range(p)] + [("g", 0, 0)]
    entries = {}

    def add(k, block, i, j, v):
        if v != 0:
            i, j = min(i, j), max(i, j)
            entries[(k, block, i, j)] = entries.get((k, block, i, j), 0.0) + v

    for k, (kind, a, b) in enumerate(variables, start=1):
        if kind == "P":  # E = e_a e_b' + e_b e_a'; M_k = [sym(E A), E B; ...], F_k = -M_k
            EA, EB = [[0.0] * n for _ in range(n)], [[0.0] * q for _ in range(n)]
            for r, c in {(a, b), (b, a)}:
                EA[r] = A[c][:]
                EB[r] = B[c][:]
            for i in range(n):
                for j in range(i, n):
                    add(k, 1, i, j, -(EA[i][j] + EA[j][i]))
                for j in range(q):
                    add(k, 1, i, n + j, -EB[i][j])
            add(k, 2, a, b, 1.0)
        elif kind == "Y":  # Y = e_a e_b': M_k = [-sym(Y C), -Y D; ...], F_k = -M_k
            YC = [[0.0] * n for _ in range(n)]
            YC[a] = C[b][:]
            for i in range(n):
                for j in range(i, n):
                    add(k, 1, i, j, YC[i][j] + YC[j][i])
            for j in range(q):
                add(k, 1, a, n + j, D[b][j])
        else:
            for j in range(q):
                add(k, 1, n + j, n + j, 1.0)
    f0 = {(1, j, n + q): Cd[j] for j in range(n) if Cd[j] != 0}
    f0[(1, n + q, n + q)] = -1.0
    out = [str(len(variables)), "2", f"{n + q + 1} {n}",
           " ".join("1" if v[0] == "g" else "0" for v in variables)]
    out += [f"0 {b} {i + 1} {j + 1} {v:.17g}" for (b, i, j), v in f0.items()]
    out += [f"{k} {b} {i + 1} {j + 1} {v:.17g}" for (k, b, i, j), v in sorted(entries.items())]
    return out, len(variables)


def main(argv):
    if not argv or argv[0].startswith("-"):
        sys.exit(__doc__)
    js = json.load(open(argv[0]))
    keep, cd_scale, rest = None, 1e4, argv[1:]
    while rest:
        opt, val = rest.pop(0), rest.pop(0)
        if opt == "--keep":
            keep = [int(x) for x in val.split(",")]
        elif opt == "--cd-scale":
            cd_scale = float(val)
        else:
            sys.exit(__doc__)
    lines, nv = sdpa_lines(*solver_units(js, keep, cd_scale))
    with tempfile.TemporaryDirectory() as d:
        dat, sol = os.path.join(d, "lin.dat-s"), os.path.join(d, "lin.sol")
        open(dat, "w").write("\n".join(lines) + "\n")
        log = subprocess.run(["csdp", dat, sol], capture_output=True, text=True).stdout
        print("\n".join(l for l in log.splitlines() if "objective" in l or "Success" in l
                        or "Failure" in l or "Gap" in l))
        x = [float(t) for t in open(sol).readline().split()]
    print(f"gamma_lin = {x[nv - 1] / cd_scale ** 2:.6e}")


if __name__ == "__main__":
    main(sys.argv[1:])
