#!/usr/bin/env python3
"""Independent ASC reference (paper Eqs. 11-13) for the shipped example curves, pure Python
(the parametric camera_rgb.csv + lens_apo.csv, and the measured Nikon D5100 + ISO lens).

t_ki = integral of L_i * S_k (* T_lens) over wavelength, for piecewise-linear curves that are zero
outside their tables. On the union of the tables' grids the product of up to three linear pieces is
a cubic per segment, which Simpson's rule integrates exactly. Then: column normalisation (largest
entry 1), the inverse by Gauss-Jordan elimination with partial pivoting, and the 2-norm condition
number from the eigenvalues of T^T T (cyclic Jacobi). Writes asc_reference.json, which
tests/colour_asc.rs compares with the Rust implementation.

Run: python3 asc_reference.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
LIGHTS = [("blue", "blue_455.csv"), ("green", "green_521.csv"), ("red", "red_632.csv")]


def read_table(name):
    rows, header = [], None
    with open(os.path.join(HERE, name)) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if not line:
                continue
            fields = line.split(",")
            try:
                rows.append([float(x) for x in fields])
            except ValueError:
                header = fields
    return header, rows


def curve(rows, col):
    return [r[0] for r in rows], [r[col] for r in rows]


def value(c, l):
    xs, ys = c
    if l < xs[0] or l > xs[-1]:
        return 0.0
    lo, hi = 0, len(xs) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= l:
            lo = mid
        else:
            hi = mid
    t = (l - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + t * (ys[hi] - ys[lo])


def integrate(curves):
    lo = max(c[0][0] for c in curves)
    hi = min(c[0][-1] for c in curves)
    if lo >= hi:
        return 0.0
    grid = sorted({x for c in curves for x in c[0] if lo < x < hi} | {lo, hi})
    total = 0.0
    for a, b in zip(grid, grid[1:]):
        f = lambda l: math.prod(value(c, l) for c in curves)
        total += (b - a) / 6.0 * (f(a) + 4.0 * f(0.5 * (a + b)) + f(b))
    return total


def inverse(m):
    n = len(m)
    a = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(m)]
    for col in range(n):
        piv = max(range(col, n), key=lambda r: abs(a[r][col]))
        a[col], a[piv] = a[piv], a[col]
        p = a[col][col]
        a[col] = [x / p for x in a[col]]
        for r in range(n):
            if r != col:
                f = a[r][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [row[n:] for row in a]


def sym_eigenvalues(s):
    n = len(s)
    a = [row[:] for row in s]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-30:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if abs(a[p][q]) < 1e-300:
                    continue
                theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s_ = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s_ * akq, s_ * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s_ * aqk, s_ * apk + c * aqk
    return [a[i][i] for i in range(n)]


def case(camera, lens):
    header, cam = read_table(camera)
    channels = header[1:]
    lights = [(name, curve(read_table(f)[1], 1)) for name, f in LIGHTS]
    extra = [curve(read_table(lens)[1], 1)] if lens else []
    raw = [[integrate([spd, curve(cam, k + 1)] + extra) for _, spd in lights] for k in range(len(channels))]
    colmax = [max(raw[k][i] for k in range(len(channels))) for i in range(len(lights))]
    norm = [[raw[k][i] / colmax[i] for i in range(len(lights))] for k in range(len(channels))]
    corr = inverse(norm)
    n = len(norm)
    tt = [[sum(norm[k][i] * norm[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
    ev = sorted(sym_eigenvalues(tt))
    return {
        "camera": camera,
        "lens": lens,
        "lights": [name for name, _ in LIGHTS],
        "light_files": [f for _, f in LIGHTS],
        "channels": channels,
        "transfer": raw,
        "transfer_normalized": norm,
        "correction": corr,
        "condition_number": math.sqrt(ev[-1] / ev[0]),
    }


def main():
    out = {
        "generated_by": "references/spectra/asc_reference.py (pure Python: Simpson per union-grid segment, Gauss-Jordan, Jacobi)",
        "cases": [
            case("camera_rgb.csv", None),
            case("camera_rgb.csv", "lens_apo.csv"),
            case("camera_nikon_d5100_npl.csv", None),
            case("camera_nikon_d5100_npl.csv", "lens_iso7589.csv"),
        ],
    }
    with open(os.path.join(HERE, "asc_reference.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
