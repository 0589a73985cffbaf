"""Acceptance measurements of the famvr Python module (issue 16) against the famvr program:

    PYTHONPATH=build/python /usr/bin/python3 bench/python_module_bench.py [build/famvr]

Checks that the numbers agree bit for bit and prints the times as JSON: a 10^6-point force
array; famvr.simulate("studies-data/fig10.json") against `famvr simulate` (whole commands); the
Figure 11 sweep through famvr.sweep against `famvr sweep` (Python overhead per point).
Timings are best of 3; on a shared machine they vary.
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import famvr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "famvr")


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        value = f()
        times.append(time.perf_counter() - t)
    return min(times), value


def cli(*args):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, check=True).stdout


out = {}
tmp = tempfile.mkdtemp(prefix="famvr_bench_")
try:
    fam = famvr.Actuator.load(os.path.join(ROOT, "data", "latex_fam.json"))
    cli_force = json.loads(cli("actuator", "--pressure-kPa", 600, "--strain", 0.15))["force_N"]
    out["force_600kPa_0.15"] = {"python": float(fam.force(600e3, 0.15)), "cli": cli_force,
                                "equal": bool(fam.force(600e3, 0.15) == cli_force)}
    rng = np.random.default_rng(0)
    P = rng.uniform(0, 700e3, 1_000_000)
    eps = rng.uniform(-0.2, 0.4, 1_000_000)
    fam.force(P, eps)
    t, _ = best(lambda: fam.force(P, eps), 5)
    out["force_1e6_points_ms"] = t * 1e3

    fig10 = os.path.join(ROOT, "studies-data", "fig10.json")
    t_cli, _ = best(lambda: cli("simulate", "--study", fig10, "--out", os.path.join(tmp, "fig10")))
    t_py, runs = best(lambda: famvr.simulate(fig10))
    with open(os.path.join(tmp, "fig10", "summary.json")) as f:
        summary = json.load(f)
    same = all(runs[r["name"]]["summary"][k] == r[k] for r in summary["runs"]
               for k in ("efficiency", "IAE_rad_s", "transitions", "switches", "chatter"))
    out["simulate_fig10"] = {"cli_s": t_cli, "python_s": t_py, "ratio": t_py / t_cli, "bit_identical": same}

    fig11 = os.path.join(ROOT, "studies-data", "fig11.json")
    threads = os.cpu_count()

    def cli_sweep():
        shutil.rmtree(os.path.join(tmp, "fig11"), ignore_errors=True)
        return cli("sweep", "--study", fig11, "--out", os.path.join(tmp, "fig11"), "--threads", threads)

    t_cli, _ = best(cli_sweep)
    t_py, table = best(lambda: famvr.sweep(fig11, threads=threads, frame=False, progress=False))
    with open(os.path.join(tmp, "fig11", "results.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    equal = list(table) == header and all(
        (str(table[h][r]) == rows[r][c]) if h == "scheme" else
        (float(table[h][r]) == float(rows[r][c]) or (np.isnan(float(rows[r][c])) and np.isnan(table[h][r])))
        for c, h in enumerate(header) for r in range(len(rows)))
    points = len(rows)
    # The engine's own evaluation time inside one call, to split off what Python adds.
    t_call, raw = best(lambda: famvr._famvr.sweep(fig11, None, "", threads, False, "0/1", False))
    out["sweep_fig11"] = {"points": points, "threads": threads, "cli_s": t_cli, "python_s": t_py,
                          "python_minus_cli_per_point_us": (t_py - t_cli) / points * 1e6,
                          "engine_evaluation_s": raw["wall_s"], "call_s": t_call,
                          "outside_evaluation_per_point_us": (t_call - raw["wall_s"]) / points * 1e6,
                          "equal_to_results_csv": equal}
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(json.dumps(out, indent=2))
