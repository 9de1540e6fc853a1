#!/usr/bin/env python3
"""Reference values of the Airy function for glare's `airy` tests (mpmath, 40 digits).

Writes references/airy/airy_mpmath.json: Ai(x), Ai'(x) on a grid of x in [-200, 60] (dense near
the origin and across the oscillatory side), the first 20 zeros a_k of Ai and a'_k of Ai', with
Ai'(a_k) and Ai(a'_k) (the maxima and minima of Ai on the negative axis).

    python3 references/airy_mpmath.py
"""
import json
import platform
import sys
from pathlib import Path

import mpmath as mp

mp.mp.dps = 40


def f(v):
    """Correctly rounded double of an mpmath number, as a JSON float."""
    return float(mp.mpf(v))


def grid():
    xs = set()
    for i in range(-400, 401):  # -4 .. 4 step 0.01
        xs.add(i / 100)
    for i in range(-1000, -400):  # -20 .. -4 step 0.02 (oscillatory side)
        xs.add(i / 50)
    for i in range(401, 1001):  # 4 .. 20 step 0.04 (decaying side)
        xs.add(i / 25)
    for v in [-200, -150.5, -100, -75.25, -50, -40, -33.3, -25, -21, 21, 25, 30, 40, 50, 60,
              1e-300, -1e-300, 1e-12, -1e-12, 1e-6, -1e-6, 1e-3, -1e-3]:
        xs.add(float(v))
    return sorted(xs)


def main():
    points = []
    for x in grid():
        xm = mp.mpf(x)
        points.append([x, f(mp.airyai(xm)), f(mp.airyai(xm, derivative=1))])
    zeros = []
    for k in range(1, 21):
        a = mp.airyaizero(k)
        ap = mp.airyaizero(k, derivative=1)
        zeros.append({
            "k": k,
            "a": f(a),
            "ai_prime_at_a": f(mp.airyai(a, derivative=1)),
            "a_prime": f(ap),
            "ai_at_a_prime": f(mp.airyai(ap)),
        })
    out = {
        "source": "mpmath",
        "version": mp.__version__,
        "python": platform.python_version(),
        "command": "python3 references/airy_mpmath.py",
        "dps": mp.mp.dps,
        "columns": ["x", "Ai(x)", "Ai'(x)"],
        "points": points,
        "zeros": zeros,
    }
    path = Path(__file__).resolve().parent / "airy" / "airy_mpmath.json"
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w") as fh:
        fh.write("{\n")
        keys = [k for k in out if k not in ("points", "zeros")]
        for k in keys:
            fh.write(f"  {json.dumps(k)}: {json.dumps(out[k])},\n")
        fh.write('  "points": [\n')
        fh.write(",\n".join("    " + json.dumps(p) for p in points))
        fh.write("\n  ],\n")
        fh.write('  "zeros": [\n')
        fh.write(",\n".join("    " + json.dumps(z) for z in zeros))
        fh.write("\n  ]\n}\n")
    tmp.replace(path)
    print(f"wrote {path} ({len(points)} points, {len(zeros)} zeros)", file=sys.stderr)


if __name__ == "__main__":
    main()
