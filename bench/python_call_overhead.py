#!/usr/bin/env python3
"""Cost of one famvr.simulate call of a short lift (issue 27: at most 0.2 ms for 200 control steps).

    PYTHONPATH=build/python python3 bench/python_call_overhead.py [--previous OLD_BUILD/python]

Times famvr.simulate on a 0.2 s lift (Ts = 1 ms: 200 control steps, one run, every sample kept)
for the module on PYTHONPATH and, with --previous, for another build's module in a subprocess
(e.g. the previous main's), best of --rounds rounds of --calls calls, CPU time per call. The
simulation alone is the run's own wall time from the summary (summary["wall_s"]).
"""

import argparse
import json
import os
import subprocess
import sys
import time

CHILD = r"""
import json, os, sys, time
import famvr
source = sys.argv[1]
calls, rounds = int(sys.argv[2]), int(sys.argv[3])
lift = {"actuator": os.path.join(source, "data", "latex_fam.json"), "arm": os.path.join(source, "data", "arm.json"),
        "scheme": "batch", "controller": {"scenario": "corrected", "c_SF": 1.0, "Ts_s": 0.001, "substeps": 1},
        "trajectory": {"theta_start_deg": 0, "theta_end_deg": 20, "duration_s": 0.2, "hold_before_s": 0,
                       "hold_after_s": 0}}
famvr.simulate(lift)
best = float("inf")
for _ in range(rounds):
    t0 = time.process_time()
    for _ in range(calls):
        r = famvr.simulate(lift)
    best = min(best, (time.process_time() - t0) / calls)
run = next(iter(r.values()))
print(json.dumps({"per_call_ms": best * 1e3, "steps": len(run["trace"]["t_s"]) - 1,
                  "simulation_ms": run["summary"].get("wall_s", float("nan")) * 1e3}))
"""


def measure(pythonpath, source, calls, rounds):
    env = dict(os.environ, PYTHONPATH=pythonpath)
    out = subprocess.run([sys.executable, "-c", CHILD, source, str(calls), str(rounds)], env=env, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    source = os.path.dirname(here)
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--current", default=os.environ.get("PYTHONPATH", os.path.join(source, "build", "python")))
    p.add_argument("--previous", help="another build's python/ folder (e.g. the previous main's)")
    p.add_argument("--calls", type=int, default=200)
    p.add_argument("--rounds", type=int, default=5)
    a = p.parse_args()
    rows = [("current", measure(a.current, source, a.calls, a.rounds))]
    if a.previous:
        rows.append(("previous", measure(a.previous, source, a.calls, a.rounds)))
    for name, r in rows:
        print(f"{name:9s} famvr.simulate, {r['steps']} control steps: {r['per_call_ms']:.3f} ms CPU per call "
              f"(the simulation itself {r['simulation_ms']:.3f} ms wall)")


if __name__ == "__main__":
    main()
