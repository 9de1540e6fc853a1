#!/usr/bin/env python3
"""Fit the cost model of `glare` (hierarchy::COSTS, study::plan::GO_CALL_S and
PLACEMENT_S_PER_LIGHT) to run times measured on this machine, and compare the plans'
estimates with measured runs.

    cargo build --release
    python3 references/fit_costs.py [--binary target/release/glare] [--out references/bench/costs-DATE.json]

Each workload runs three times and keeps the fastest (the machine may be shared). The Mie and
Debye constants are fitted by least squares on the relative error of the very formula
`study::image::estimate` uses:

    no orders:  t = a N + (a N + b N P) / T
    k orders:   t = a N + c N + (a N + b N P + k (c N + d N P)) / T

N = Wiscombe's terms, P = quadrature points, T = threads; a = mie_per_term,
b = mie_per_term_angle, c = debye_per_term, d = debye_per_term_angle. Single-angle `glare mie`
and `glare debye` runs pin a and c. GO and Airy per-angle costs come from
`glare convergence models`; GO_CALL_S and PLACEMENT_S_PER_LIGHT from a GO-only `glare run`.
Pure Python (no numpy), standard library only.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time


def run_json(binary, args):
    out = subprocess.run([binary, *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def best_elapsed(binary, args, runs=3):
    best, doc = float("inf"), None
    for _ in range(runs):
        d = run_json(binary, args)
        if d["elapsed_s"] < best:
            best, doc = d["elapsed_s"], d
    return best, doc


def wiscombe(x):
    return max(int(x + 4.05 * x ** (1.0 / 3.0) + 2.0), 1)


def solve(rows, rhs):
    """Least squares by the normal equations (4 unknowns, well conditioned after scaling)."""
    n = len(rows[0])
    scale = [max(abs(r[j]) for r in rows) or 1.0 for j in range(n)]
    a = [[sum(r[i] / scale[i] * r[j] / scale[j] for r in rows) for j in range(n)] for i in range(n)]
    b = [sum(r[i] / scale[i] * y for r, y in zip(rows, rhs)) for i in range(n)]
    for k in range(n):  # Gauss-Jordan with partial pivoting
        p = max(range(k, n), key=lambda i: abs(a[i][k]))
        a[k], a[p], b[k], b[p] = a[p], a[k], b[p], b[k]
        for i in range(n):
            if i != k and a[k][k] != 0.0:
                f = a[i][k] / a[k][k]
                a[i] = [u - f * v for u, v in zip(a[i], a[k])]
                b[i] -= f * b[k]
    return [b[i] / a[i][i] / scale[i] for i in range(n)]


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default="target/release/glare")
    ap.add_argument("--out", help="write the measurements and the fit as JSON")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    args = ap.parse_args()
    g, threads = args.binary, float(args.threads)
    rows, rhs, samples = [], [], []

    def add(features, t, what):
        rows.append([f / t for f in features])
        rhs.append(1.0)
        samples.append({"workload": what, "measured_s": t, "features": features})

    for x in [1e4, 3e4, 1e5, 3e5]:
        n = wiscombe(x)
        t, _ = best_elapsed(g, ["mie", "--x", str(x), "--m", "1.3317", "--angles", "90", "--json"])
        add([n, n / threads, 0.0, 0.0], t, f"mie x={x:g} 1 angle")
        t, _ = best_elapsed(g, ["debye", "--x", str(x), "--m", "1.3317", "--angles", "90", "--orders", "0", "--json"])
        add([n, 0.0, n, 0.0], t, f"debye x={x:g} 1 angle")
        for orders in [None, "all"]:
            cmd = ["image", "--theta", "95", "--x", str(x), "--m", "1.3317", "--json", "--quiet"]
            if orders:
                cmd += ["--orders", orders]
            t, doc = best_elapsed(g, cmd)
            p = doc["quadrature_points"]
            k = 8 if orders else 0
            f = [n + n / threads, n * p / threads, (n + k * n / threads) if k else 0.0, k * n * p / threads]
            add(f, t, f"image x={x:g} orders={orders or 'none'} P={p}")
    a, b, c, d = solve(rows, rhs)
    fit = {"mie_per_term": a, "mie_per_term_angle": b, "debye_per_term": c, "debye_per_term_angle": d}
    for s in samples:
        s["fitted_s"] = sum(f * v for f, v in zip(s["features"], [a, b, c, d]))
        s["ratio_fit_over_measured"] = s["fitted_s"] / s["measured_s"]

    # GO and Airy per angle (glare convergence models times them, best of 3)
    models = run_json(g, ["convergence", "models", "--x", "1e3", "--orders", "2", "--json"])
    case = models["cases"][0]
    per = {m["model"]: m["seconds"] / case["angles"] for m in case["models"]}
    fit["go_per_angle"], fit["airy_per_angle"] = per["go"], per["airy"]

    # GO_CALL_S and PLACEMENT_S_PER_LIGHT from a GO-only run of the paper rig
    scene = subprocess.run([g, "run", "--print-scene"], capture_output=True, text=True, check=True).stdout
    scene = scene.replace("images = true", "images = false").replace("plots = true", "plots = false")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "go.toml")
        with open(path, "w") as f:
            f.write(scene)
        plan = run_json(g, ["plan", path, "--json"])
        go_angles = sum(s["inputs"].get("angles", 0) for s in plan["steps"] if s["name"].startswith("go_"))
        lights = sum(1 for s in plan["steps"] if s["name"].startswith("go_"))
        best = None
        for _ in range(3):
            start = time.perf_counter()
            report = run_json(g, ["run", path, "--out", os.path.join(tmp, "out"), "--json", "--quiet"])
            wall = time.perf_counter() - start
            if best is None or wall < best[0]:
                best = (wall, report)
        wall, report = best
        placement = report["placement"]["elapsed_s"]
        fit["go_call_s"] = max(report["elapsed_s"] - placement, 0.0) / go_angles
        fit["placement_s_per_light"] = placement / lights
        go_run = {"wall_s": wall, "elapsed_s": report["elapsed_s"], "plan_estimated_s": plan["estimated_total_s"]}

    doc = {
        "cpu": cpu_name(),
        "threads": threads,
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "load_average": os.getloadavg(),
        "fit": fit,
        "samples": samples,
        "go_only_run": go_run,
    }
    for s in samples:
        print(f"{s['workload']:<40} measured {s['measured_s']:.4f} s  fit {s['fitted_s']:.4f} s  ratio {s['ratio_fit_over_measured']:.2f}")
    print(json.dumps({"cpu": doc["cpu"], "load": doc["load_average"], "fit": fit, "go_only_run": go_run}, indent=2))
    if args.out:
        with open(args.out, "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    sys.exit(main())
