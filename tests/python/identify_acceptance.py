"""Acceptance of issue 31 (run by hand, numbers in the closing note; not a ctest: it takes minutes).

1. Two recordings of a held-out true plant from the independent numpy generator (identify_reference.py):
   M_ext 0.32 kg, b 7.5 N s/m, s_eps 0.93, sensor offset 0.3 deg; 500 Hz, 0.02 deg and 500 Pa noise.
   `famvr identify` on the first with the nominal study; the second predicted (--validate).
2. Coverage: the same clean lift with 50 noise seeds; how often each 95 % interval holds the truth.

Usage: identify_acceptance.py FAMVR_BINARY WORK_DIR [replicates]
"""
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import identify_reference as ref  # noqa: E402

ESTIMATE = ["arm.M_ext_kg", "arm.b_damping_N_s_per_m", "s_eps", "theta_offset_deg"]
STUDY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "studies-data", "identify_nominal.json")


def identify(famvr, rec, out, validate=None):
    args = [famvr, "identify", "--study", STUDY, "--recording", rec, "--estimate", ",".join(ESTIMATE), "--out", out]
    if validate:
        args += ["--validate", validate]
    start = time.time()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "identified.json")) as f:
        return json.load(f), time.time() - start


def wilson(hits, n, z=1.959963984540054):
    """Wilson score interval of a binomial proportion."""
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def main():
    famvr, work = sys.argv[1], sys.argv[2]
    replicates = int(sys.argv[3]) if len(sys.argv) > 3 else 50
    os.makedirs(work, exist_ok=True)
    truth = {"arm.M_ext_kg": 0.32, "arm.b_damping_N_s_per_m": 7.5, "s_eps": 0.93, "theta_offset_deg": 0.3}
    kw = dict(m_ext=0.32, b_damping=7.5, s_eps=0.93)
    start = time.time()
    clean = ref.simulate(**kw)
    held_out = ref.simulate(waypoints=(5, 35, 15, 42), move_s=0.7, hold_s=0.3, **kw)
    print(f"generated {len(clean)} + {len(held_out)} samples in {time.time() - start:.1f} s")
    rec1, rec2 = os.path.join(work, "rec1.csv"), os.path.join(work, "rec2.csv")
    ref.write_csv(rec1, ref.with_noise(clean, 0.3, seed=1))
    ref.write_csv(rec2, ref.with_noise(held_out, 0.3, seed=2))
    result, wall = identify(famvr, rec1, os.path.join(work, "identified"), rec2)
    print(f"identify: {wall:.1f} s, residual RMS {result['residual_rms_deg']:.4f} deg, "
          f"sigma_theta estimate {result['sigma_theta_estimate_deg']:.4f} deg")
    ok = True
    for name, true in truth.items():
        p = result["parameters"][name]
        err = p["value"] - true
        rel = abs(err) / abs(true)
        inside = p["low"] <= true <= p["high"]
        good = (abs(err) <= 0.1 if name == "theta_offset_deg" else rel <= 0.05) and inside
        ok = ok and good
        print(f"  {name}: {p['value']:.5g} +- {p['std_error']:.2g} [{p['low']:.5g}, {p['high']:.5g}] truth {true} "
              f"error {err:+.3g} ({100 * rel:.2f} %) inside {inside} -> {'ok' if good else 'FAIL'}")
    v = result["validation"]
    print(f"  held-out: RMSE {v['rmse_deg']:.4f} deg, fit {v['fit_percent']:.2f} % -> "
          f"{'ok' if v['fit_percent'] >= 90 else 'FAIL'}")
    ok = ok and v["fit_percent"] >= 90
    if replicates > 0:
        hits = {n: 0 for n in truth}
        white_hits = {n: 0 for n in truth}
        z = {n: [] for n in truth}
        for seed in range(100, 100 + replicates):
            rec = os.path.join(work, "cov.csv")
            ref.write_csv(rec, ref.with_noise(clean, 0.3, seed=seed))
            r, _ = identify(famvr, rec, os.path.join(work, "cov"))
            for n, true in truth.items():
                p = r["parameters"][n]
                hits[n] += p["low"] <= true <= p["high"]
                white_hits[n] += abs(p["value"] - true) <= 1.96 * p["std_error_white_noise"]
                z[n].append((p["value"] - true) / p["std_error"])
        for n in truth:
            share = 100.0 * hits[n] / replicates
            lo, hi = wilson(hits[n], replicates)
            print(f"  coverage {n}: {hits[n]}/{replicates} = {share:.0f} % (Wilson 95 % [{100 * lo:.0f}, {100 * hi:.0f}] %)"
                  f" z mean {np.mean(z[n]):+.2f} sd {np.std(z[n], ddof=1):.2f}; white-noise intervals "
                  f"{white_hits[n]}/{replicates} -> {'ok' if 88 <= share <= 99 else 'FAIL'}")
    print("ACCEPTED" if ok else "NOT ACCEPTED")


if __name__ == "__main__":
    main()
