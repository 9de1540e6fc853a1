#!/usr/bin/env python3
"""Times miepython (numba JIT on), scattnlay and glare on the same Mie work, in one run.

  (a) S1, S2 at 20,000 angles evenly in 80..150 deg for x = 9942, m = 1.3317
  (b) Q's (qext, qsca, qback, g) for 1,000 sizes x evenly in [1, 1000], m = 1.3317

Best of --repeat runs after a warm-up (the JIT compile is not timed). scattnlay's S(theta) costs
~O(N^2) per angle here (minutes for a few dozen angles at x = 9942), so (a) for scattnlay is timed on
--scattnlay-angles angles (evenly in 80..150) and extrapolated linearly to 20,000; the JSON says so.
  (c) the whole process `glare mie --x 9942 --m 1.3317+1e-8i --angles 80:150:0.0035 --json` against
      miepython's S1_S2 on the same 20,001 angles and m (conj: 1.3317-1e-8j)

The peer times are written to --out first (with the CPU's /proc/cpuinfo model name); then glare runs
beside them: `target/release/glare bench mie --json --peers OUT` (glare computes the ratios from that
file, which it accepts only from this CPU and under an hour old) and (c) is timed as a process, best of
--repeat. GLARE_SIMD=avx512|avx2|portable (or --simd) picks glare's kernel. scattnlay is skipped
if not installed; glare with --no-rust.

Usage: python references/bench_peers.py [--repeat 3] [--scattnlay-angles 8] [--no-rust] [--simd avx2]
Writes references/bench_peers.json.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

os.environ["MIEPYTHON_USE_JIT"] = "1"  # must be set before miepython is imported

import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
M = 1.3317
X_ANGLES = 9942.0
N_ANGLES = 20000
SIZES = np.linspace(1.0, 1000.0, 1000)


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), times


PROCESS_ANGLES = 80.0 + 0.0035 * np.arange(20001)  # 80:150:0.0035 as glare's --angles parses it
PROCESS_ARGS = ["mie", "--x", "9942", "--m", "1.3317+1e-8i", "--angles", "80:150:0.0035", "--json"]


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def bench_miepython(repeat):
    import miepython
    assert miepython.USE_JIT, "miepython JIT is off"
    mu = np.cos(np.radians(np.linspace(80.0, 150.0, N_ANGLES)))
    m = complex(M, 0.0)
    # warm-up: compiles every jitted path used below
    miepython.S1_S2(m, 50.0, mu[:10], norm="wiscombe")
    miepython.efficiencies_mx(m, SIZES[:5])
    ta, ta_all = best_of(lambda: miepython.S1_S2(m, X_ANGLES, mu, norm="wiscombe"), repeat)
    tb, tb_all = best_of(lambda: miepython.efficiencies_mx(m, SIZES), repeat)
    mu_p = np.cos(np.radians(PROCESS_ANGLES))
    tc, tc_all = best_of(lambda: miepython.S1_S2(complex(M, -1e-8), X_ANGLES, mu_p, norm="wiscombe"),
                         repeat)
    from importlib.metadata import version
    return {"version": "miepython %s, numba %s, JIT on" % (version("miepython"), version("numba")),
            "angles20000_s": ta, "sizes1000_s": tb, "angles_runs": ta_all, "sizes_runs": tb_all,
            "process_workload_s": tc, "process_workload_runs": tc_all}


def bench_scattnlay(repeat, n_sub):
    from scattnlay import scattnlay
    from importlib.metadata import version
    x = np.array([X_ANGLES])
    m = np.array([complex(M, 0.0)])
    th_sub = np.radians(np.linspace(80.0, 150.0, n_sub))
    scattnlay(np.array([10.0]), m, th_sub[:2])  # warm-up
    # per-angle cost from two angle counts; the remainder is the coefficient part
    t1, _ = best_of(lambda: scattnlay(x, m, th_sub[:1]), 1)
    tn, tn_all = best_of(lambda: scattnlay(x, m, th_sub), 1)
    per_angle = (tn - t1) / (n_sub - 1)
    ta = t1 + per_angle * (N_ANGLES - 1)
    xs = SIZES.reshape(-1, 1)
    ms = np.full((len(SIZES), 1), complex(M, 0.0))
    tb, tb_all = best_of(lambda: scattnlay(xs, ms), repeat)
    return {"version": "scattnlay %s (double precision; no multiprecision module in the wheel)" % version(
        "scattnlay"), "angles20000_s": ta, "angles_extrapolated_from": n_sub,
            "angles_measured": {"1": t1, str(n_sub): tn}, "sizes1000_s": tb, "sizes_runs": tb_all}


def bench_glare(peers_file, repeat):
    """glare bench mie with the peer times of `peers_file`, then the whole `glare mie` process."""
    build = ["cargo", "build", "--release", "--quiet"]
    p = subprocess.run(build, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        return None, "`%s` exited %d: %s" % (" ".join(build), p.returncode, p.stderr.strip()[-300:])
    exe = os.path.join(ROOT, "target", "release", "glare")
    cmd = [exe, "bench", "mie", "--json", "--repeat", str(repeat), "--peers", peers_file]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=3600)
    if p.returncode != 0:
        return None, "`%s` exited %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-300:])
    try:
        d = json.loads(p.stdout)
    except ValueError:
        return None, "could not parse glare's output: %s" % p.stdout[-300:]
    d["command"] = " ".join(cmd)
    proc = [exe] + PROCESS_ARGS

    def once():
        subprocess.run(proc, cwd=ROOT, stdout=subprocess.DEVNULL, check=True)

    once()  # warm the page cache
    tc, tc_all = best_of(once, repeat)
    d["process"] = {"command": " ".join(proc), "wall_s": tc, "runs": tc_all}
    return d, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scattnlay-angles", type=int, default=8)
    ap.add_argument("--no-rust", action="store_true")
    ap.add_argument("--simd", choices=["avx512", "avx2", "portable"], help="GLARE_SIMD for glare")
    ap.add_argument("--out", default=os.path.join(HERE, "bench_peers.json"))
    args = ap.parse_args()
    if args.simd:
        os.environ["GLARE_SIMD"] = args.simd
    res = {
        "work": {"angles20000": "S1,S2 at 20000 angles evenly in 80..150 deg, x=9942, m=1.3317",
                 "sizes1000": "qext,qsca,qback,g for 1000 x evenly in [1,1000], m=1.3317"},
        "machine": {"nproc": os.cpu_count(), "cpu_model": cpu_model(), "arch": platform.machine(),
                    "loadavg_start": os.getloadavg(), "python": platform.python_version()},
        "command": "python " + " ".join([os.path.relpath(sys.argv[0])] + sys.argv[1:]),
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    print("miepython ...", flush=True)
    res["miepython"] = bench_miepython(args.repeat)
    print("scattnlay ...", flush=True)
    try:
        res["scattnlay"] = bench_scattnlay(args.repeat, args.scattnlay_angles)
    except ImportError as e:
        res["scattnlay"] = {"skipped": "not installed (%s)" % e}
    with open(args.out, "w") as f:  # the peers first: glare reads them from this file
        json.dump(res, f, indent=1)
    if args.no_rust:
        g, msg = None, "skipped (--no-rust)"
    else:
        print("glare (GLARE_SIMD=%s) ..." % os.environ.get("GLARE_SIMD", "best"), flush=True)
        g, msg = bench_glare(args.out, args.repeat)
    res["glare"] = g if g is not None else {"skipped": msg}
    res["machine"]["loadavg_end"] = os.getloadavg()
    print()
    print("%-10s %16s %16s %12s %12s" % ("", "20000 angles [s]", "1000 sizes [s]", "ratio a", "ratio b"))
    for name in ("miepython", "scattnlay", "glare"):
        r = res[name]
        if "skipped" in r:
            print("%-10s %s" % (name, r["skipped"]))
            continue
        ra = rb = ""
        if g is not None and name != "glare":
            ra = "%.1fx" % (r["angles20000_s"] / g["angles20000_s"])
            rb = "%.1fx" % (r["sizes1000_s"] / g["sizes1000_s"])
            res[name]["ratio_to_glare"] = {"angles20000": r["angles20000_s"] / g["angles20000_s"],
                                           "sizes1000": r["sizes1000_s"] / g["sizes1000_s"]}
        note = " (extrapolated)" if name == "scattnlay" else ""
        print("%-10s %16.4f %16.4f %12s %12s%s" % (name, r["angles20000_s"], r["sizes1000_s"], ra, rb, note))
    if g is None:
        print("ratios (peer/glare) need the glare side:", msg)
    else:
        mp = res["miepython"]["process_workload_s"]
        gp = g["process"]["wall_s"]
        res["process_ratio"] = {"miepython_s": mp, "glare_process_s": gp, "ratio": mp / gp}
        print("whole process `glare %s`: %.4f s; miepython-JIT S1_S2 on the same angles %.4f s: %.1fx"
              % (" ".join(PROCESS_ARGS), gp, mp, mp / gp))
    with open(args.out, "w") as f:
        json.dump(res, f, indent=1)
    print("wrote", os.path.relpath(args.out))


if __name__ == "__main__":
    main()
