#!/usr/bin/env python3
"""Speed of the Python package against miepython with its numba JIT, in the same process.

  (a) glare.efficiencies over 100,000 sizes x evenly in [0.01, 100], m = 1.3317
      vs miepython.efficiencies_mx(m, x)
  (b) glare.mie at 20,000 angles evenly in 80…150° for x = 9942, m = 1.3317
      vs miepython.S1_S2(m, x, mu) (coefficients included on both sides)
  (c) the cost of one scalar call: glare.efficiencies(0.01, 1.33), glare.mie(0.01, 1.33, 90.0),
      glare.index("water", 632.0), glare.orders(125.0, index=1.33), and miepython's scalar call

glare sums the series to full double precision by default (more terms than miepython's
Wiscombe N), so (b) is also timed with wiscombe=True, the same term count as miepython. Best of
--repeat runs after a warm-up (the JIT compile is not timed). Needs: pip install miepython numba.

Usage: python python/bench/speed.py [--repeat 5] [--json out.json]
"""
import argparse
import json
import math
import os
import platform
import sys
import time

os.environ.setdefault("MIEPYTHON_USE_JIT", "1")  # before miepython is imported

import numpy as np  # noqa: E402

import glare  # noqa: E402

M = 1.3317
X_ANGLES = 9942.0
SIZES = np.linspace(0.01, 100.0, 100_000)
ANGLES = np.linspace(80.0, 150.0, 20_000)


def cpu():
    name, avx512 = platform.processor() or platform.machine(), False
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name") and name in ("", platform.machine()):
                    name = line.split(":", 1)[1].strip()
                if line.startswith("flags"):
                    avx512 = " avx512f " in line + " "
                    break
    except OSError:
        pass
    return {"model": name, "avx512f": avx512, "cores": os.cpu_count()}


def best_of(fn, repeat):
    """Best wall-clock seconds of `repeat` runs, and the process CPU seconds of that run (on a
    busy machine wall time includes waiting for a core; CPU time does not)."""
    best = (float("inf"), float("inf"))
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        wall, cpu_s = time.perf_counter() - t0, time.process_time() - c0
        best = min(best, (wall, cpu_s))
    return best


def per_call(fn, seconds=0.5):
    """Seconds per call, (wall, CPU time of this thread), over about `seconds` of calls, best of
    three such runs. The thread's CPU time is what the call costs when a core is free."""
    n = 100
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt > 0.05:
            break
        n *= 4
    n = max(n, int(n * seconds / dt))
    best = (float("inf"), float("inf"))
    for _ in range(3):
        c0, t0 = time.thread_time(), time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, ((time.perf_counter() - t0) / n, (time.thread_time() - c0) / n))
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args()
    import miepython
    from importlib.metadata import version

    if not miepython.USE_JIT:
        sys.exit("miepython's JIT is off (set MIEPYTHON_USE_JIT=1 and install numba)")
    mu = np.cos(np.radians(ANGLES))
    m = complex(M, 0.0)  # real m: the same sphere in both conventions (miepython: n - ik)

    # warm-up: every jitted path of miepython, and glare's thread pool
    miepython.efficiencies_mx(m, SIZES[:10])
    miepython.S1_S2(m, 50.0, mu[:10], norm="wiscombe")
    glare.efficiencies(SIZES[:1000], M)
    glare.mie(50.0, M, ANGLES[:10])

    # agreement first: the two codes compute the same numbers
    q_glare = glare.efficiencies(SIZES[::97], M)
    q_mp = miepython.efficiencies_mx(m, SIZES[::97])
    agree_q = float(np.max(np.abs(q_glare.qext - q_mp[0]) / q_mp[0]))
    s_glare = glare.mie(X_ANGLES, M, ANGLES[::50], wiscombe=True)
    s_mp = np.conj(miepython.S1_S2(m, X_ANGLES, mu[::50], norm="wiscombe")[0])
    agree_s = float(np.max(np.abs(s_glare.s1 - s_mp)) / np.max(np.abs(s_mp)))

    load_start = os.getloadavg()
    res = {
        "work": {
            "sizes100000": "qext, qsca, qback, g for 100,000 x evenly in [0.01, 100], m = 1.3317",
            "angles20000": "S1, S2 at 20,000 angles evenly in 80..150 deg, x = 9942, m = 1.3317",
        },
        "cpu": cpu(),
        "python": platform.python_version(),
        "versions": {"glare": glare.__version__, "miepython": version("miepython"),
                     "numba": version("numba"), "numpy": np.__version__},
        "repeat": args.repeat,
    }
    t = {}
    t["glare_sizes"] = best_of(lambda: glare.efficiencies(SIZES, M), args.repeat)
    t["miepython_sizes"] = best_of(lambda: miepython.efficiencies_mx(m, SIZES), args.repeat)
    t["glare_angles"] = best_of(lambda: glare.mie(X_ANGLES, M, ANGLES), args.repeat)
    t["glare_angles_wiscombe"] = best_of(lambda: glare.mie(X_ANGLES, M, ANGLES, wiscombe=True),
                                         args.repeat)
    t["miepython_angles"] = best_of(lambda: miepython.S1_S2(m, X_ANGLES, mu, norm="wiscombe"),
                                    args.repeat)
    calls = {
        "glare.efficiencies(0.01, 1.33)": per_call(lambda: glare.efficiencies(0.01, 1.33)),
        "glare.mie(0.01, 1.33, 90.0)": per_call(lambda: glare.mie(0.01, 1.33, 90.0)),
        "glare.size_parameter(2.0, 632.0)": per_call(lambda: glare.size_parameter(2.0, 632.0)),
        "glare.index('water', 632.0)": per_call(lambda: glare.index("water", 632.0)),
        "miepython.efficiencies_mx(1.33, 0.01)": per_call(lambda: miepython.efficiencies_mx(1.33, 0.01)),
        "math.hypot(1.0, 2.0) (a C builtin, for scale)": per_call(lambda: math.hypot(1.0, 2.0)),
    }
    # the Rust work inside one scalar efficiencies call: the vectorised call on one thread
    tiny = np.full(63, 0.01)  # < 64 sizes stay on the calling thread
    inside = per_call(lambda: glare.efficiencies(tiny, 1.33))[1] / 63
    res["load_average"] = {"start": load_start, "end": os.getloadavg()}
    res["seconds_wall_cpu"] = t
    ratio = lambda a, b, k: t[a][k] / t[b][k]  # noqa: E731
    res["ratios_miepython_over_glare_wall"] = {
        "sizes100000": ratio("miepython_sizes", "glare_sizes", 0),
        "angles20000": ratio("miepython_angles", "glare_angles", 0),
        "angles20000_same_terms": ratio("miepython_angles", "glare_angles_wiscombe", 0),
    }
    res["ratios_miepython_over_glare_cpu"] = {
        "sizes100000": ratio("miepython_sizes", "glare_sizes", 1),
        "angles20000": ratio("miepython_angles", "glare_angles", 1),
        "angles20000_same_terms": ratio("miepython_angles", "glare_angles_wiscombe", 1),
    }
    res["scalar_call_s_wall_cpu"] = calls
    eff_cpu = calls["glare.efficiencies(0.01, 1.33)"][1]
    res["scalar_efficiencies_rust_work_cpu_s"] = inside
    res["scalar_efficiencies_overhead_cpu_s"] = eff_cpu - inside
    res["agreement"] = {"qext_max_rel_diff": agree_q, "s1_max_diff_over_max": agree_s}

    c = res["cpu"]
    print(f"CPU: {c['model']} ({c['cores']} cores, avx512f: {'yes' if c['avx512f'] else 'no'}); "
          f"load average {load_start[0]:.2f} at start, {res['load_average']['end'][0]:.2f} at end")
    print(f"versions: {res['versions']}")
    rw, rc = res["ratios_miepython_over_glare_wall"], res["ratios_miepython_over_glare_cpu"]
    print("                         glare wall / CPU s     miepython-JIT wall / CPU s   ratio wall / CPU")
    for label, a, b, key in [("(a) 100,000 sizes", "glare_sizes", "miepython_sizes", "sizes100000"),
                             ("(b) 20,000 angles", "glare_angles", "miepython_angles", "angles20000"),
                             ("    same terms", "glare_angles_wiscombe", "miepython_angles",
                              "angles20000_same_terms")]:
        print(f"{label:22s} {t[a][0]:9.4f} / {t[a][1]:8.4f}   {t[b][0]:12.4f} / {t[b][1]:8.4f}"
              f"   {rw[key]:7.1f}x / {rc[key]:5.1f}x")
    print("(c) one scalar call (wall / CPU time of the calling thread):")
    for name, (w, cs) in calls.items():
        print(f"    {name:46s} {w * 1e6:8.2f} / {cs * 1e6:6.2f} µs")
    print(f"    Rust work of one efficiencies(0.01) sphere {inside * 1e6:.2f} µs CPU; call overhead "
          f"{res['scalar_efficiencies_overhead_cpu_s'] * 1e6:.2f} µs CPU")
    print(f"agreement: Q_ext max rel. diff {agree_q:.1e}; S1 (same terms) max diff/max {agree_s:.1e}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)
        print("wrote", args.json)


if __name__ == "__main__":
    main()
