"""famvr gsa's point estimates against SALib's formulas (tests/python/salib_reference.py: SALib's
sobol.analyze and morris.analyze re-implemented with numpy, cited there), on tables famvr wrote:
Ishigami and the G function (first and second order), the same outputs with a large mean (the
uncentred estimator of X13 fails there), and Morris (mu, mu*, sigma with 1 / (r - 1))."""

import csv
import os

import numpy as np

import famvr
from conftest import write_json
from salib_reference import morris_analyze, sobol_analyze

TOL = 1e-12


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def column(path, name):
    header, rows = read_table(path)
    return np.array([float(r[header.index(name)]) for r in rows])


def write_results_with(folder, source, transform):
    """source's study.json, design.csv and results.csv with y -> transform(y), in folder."""
    os.makedirs(folder, exist_ok=True)
    for name in ("study.json", "design.csv"):
        with open(os.path.join(source, name), "rb") as f, open(os.path.join(folder, name), "wb") as g:
            g.write(f.read())
    header, rows = read_table(os.path.join(source, "results.csv"))
    y = header.index("y")
    with open(os.path.join(folder, "results.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            r = list(r)
            r[y] = repr(transform(float(r[y])))
            w.writerow(r)


def check_sobol(folder, d, second_order):
    y = column(os.path.join(folder, "results.csv"), "y")
    S1, ST, S2 = sobol_analyze(y, d, second_order)
    scale = max(1.0, np.abs(S1).max(), np.abs(ST).max())
    famvr_s1 = column(os.path.join(folder, "indices.csv"), "S1")
    famvr_st = column(os.path.join(folder, "indices.csv"), "ST")
    worst = max(np.abs(famvr_s1 - S1).max(), np.abs(famvr_st - ST).max())
    if second_order:
        s2 = column(os.path.join(folder, "indices2.csv"), "S2")
        pairs = [(j, k) for j in range(d) for k in range(j + 1, d)]
        worst = max(worst, max(abs(s2[q] - S2[j, k]) for q, (j, k) in enumerate(pairs)))
    assert worst <= TOL * scale, worst
    # SALib's normal form beside the percentile interval: a positive half-width per index.
    assert (column(os.path.join(folder, "indices.csv"), "S1_conf") > 0).all()
    assert (column(os.path.join(folder, "indices.csv"), "ST_conf") > 0).all()
    return S1


def test_sobol_equals_salib_formulas_including_large_means(workdir):
    cases = [("ishigami", {"model": "ishigami"}, 3), ("g", {"model": {"sobol_g": [0, 1, 4.5, 9]}}, 4)]
    for name, model, d in cases:
        for second_order in (False, True):
            gsa = dict(model, N=256, seed=3, bootstrap=100, second_order=second_order)
            study = write_json(os.path.join(workdir, f"{name}_{second_order}.json"), {"gsa": gsa})
            out = os.path.join(workdir, f"{name}_{second_order}")
            famvr.gsa(study, out=out, threads=1, frame=False)
            S1 = check_sobol(out, d, second_order)
            # A lift-like output: mean / sd ~ 30 (efficiency ~ 10). The uncentred X13 would differ
            # from SALib by ~ mean / sd / sqrt(N) here; famvr must not.
            shifted = out + "_mean"
            write_results_with(shifted, out, lambda v: 0.01 * v + 1.0)
            famvr.gsa(analyze=shifted, threads=1, frame=False)
            assert np.abs(check_sobol(shifted, d, second_order) - S1).max() < 1e-12


def test_morris_equals_salib_formulas(workdir):
    gsa = {"model": {"sobol_g": [0, 1, 4.5, 9]}, "method": "morris", "trajectories": 20, "levels": 4, "seed": 2,
           "bootstrap": 100}
    study = write_json(os.path.join(workdir, "morris.json"), {"gsa": gsa})
    out = os.path.join(workdir, "morris")
    famvr.gsa(study, out=out, threads=1, frame=False)
    results = os.path.join(out, "results.csv")
    header, _ = read_table(results)
    x = np.column_stack([column(results, f"x{i + 1}") for i in range(4)])
    mu, mu_star, sigma = morris_analyze(x, column(results, "y"), 4)
    indices = os.path.join(out, "indices.csv")
    for name, ref in (("mu", mu), ("mu_star", mu_star), ("sigma", sigma)):
        np.testing.assert_allclose(column(indices, name), ref, rtol=0, atol=1e-12 * max(1.0, np.abs(ref).max()),
                                   err_msg=name)
    assert (column(indices, "mu_star_conf") > 0).all()
    # Morris trajectories are no sample of the inputs: no chatter probability (X17).
    assert "chatter_probability" not in famvr.gsa(analyze=out, out=out + "_again", frame=False)["indices.json"]
