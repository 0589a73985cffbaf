"""The REPORT.md section of a `famvr gsa` output folder (issue 14): what drives chatter, IAE and
efficiency, read from indices.json (nothing recomputed).

    import report_gsa
    report_gsa.gsa_section(R, "gsa_lift")   # R: report.py's Report
"""

import math
import os

from _common import read_json, short


def _fmt(x):
    """An index with two decimals (not _common.fmt's significant digits): S1, ST, mu*, ..."""
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.2f}"


def _drivers(entries, key="ST", threshold=0.05):
    ranked = sorted((e for e in entries if e.get(key) is not None), key=lambda e: -e[key])
    return [e for e in ranked if e[key] >= threshold][:3]


def _chatter_sentence(c, lead=" The chatter probability over the input ranges is"):
    """X17: the fraction of draws (the N rows of A) that chatter, with both 95 % intervals."""
    if not c:
        return ""
    return (f"{lead} {_fmt(c['probability'])} "
            f"(95 %: Wilson {_fmt(c['wilson_low'])} to {_fmt(c['wilson_high'])}, Clopper-Pearson "
            f"{_fmt(c.get('clopper_pearson_low'))} to {_fmt(c.get('clopper_pearson_high'))}; "
            f"{c['chattering_draws']} of {c['draws']} draws, the rows of A).")


def gsa_section(R, folder="gsa_lift", title="Global sensitivity of a lift (famvr gsa)"):
    path = R.p(folder, "indices.json")
    if not os.path.exists(path):
        return
    j = read_json(path)
    R.add(f"## {title}")
    R.add("")
    sobol = j["method"] == "sobol"
    runs = j.get("runs") or [""]
    factors = ", ".join(f"`{f}` {d['dist']} [{d.get('a', '')}, {d.get('b', '')}]" for f, d in j["factors"].items())
    size = f"N = {j['N']} (Saltelli design, {j['rows_per_run']} lifts per scheme)" if sobol else \
        f"r = {j['trajectories']} Morris trajectories"
    R.add(f"Factors: {factors}; {size}, seed {j['seed']}, 95 % bootstrap intervals "
          f"({j['bootstrap_resamples']} resamples).")
    R.add("")
    key = "ST" if sobol else "mu_star"
    rows = []
    for run in runs:
        for output in j["outputs"]:
            sel = [e for e in j["indices"] if e.get("run", "") == run and e["output"] == output]
            top = _drivers(sel, key, 0.0)[:3]
            cells = [f"{short(e['factor'])} {_fmt(e[key])}" + (f" (S1 {_fmt(e['S1'])})" if sobol else "")
                     for e in top]
            rows.append([run or "-", output] + cells + [""] * (3 - len(cells)))
    R.table(["scheme", "output", f"largest {key}", "second", "third"], rows)
    chatter = {c.get("run", ""): c for c in j.get("chatter_probability", [])}
    # One paragraph: what drives chatter, IAE and efficiency, from the numbers above.
    parts = []
    for run in runs:
        said = []
        for output, name in (("chatter", "chatter"), ("IAE_rad_s", "the tracking error (IAE)"),
                             ("efficiency", "efficiency")):
            sel = [e for e in j["indices"] if e.get("run", "") == run and e["output"] == output]
            top = _drivers(sel, key)
            if not sel:
                continue
            if not top:
                said.append(f"{name} depends on no single factor ({key} < 0.05 for all)")
                continue
            names = " and ".join(f"{short(e['factor'])} ({key} {_fmt(e[key])})" for e in top[:2])
            inter = ""
            if sobol:
                gap = sum(e["ST"] - e["S1"] for e in sel if e["ST"] is not None and e["S1"] is not None)
                inter = "; mostly through interactions" if gap > 0.5 * sum(e["ST"] for e in top) else ""
            said.append(f"{name} is driven by {names}{inter}")
        c = chatter.get(run)
        parts.append((f"For {run} recruitment, " if run else "") + "; ".join(said) + "." + _chatter_sentence(c))
    if "any" in chatter and "any" not in runs:
        parts.append(_chatter_sentence(chatter["any"], "The probability that a draw chatters under some scheme is"))
    R.add(" ".join(parts))
    constant = [w for w in j.get("warnings", []) if "constant output, no index" in w]
    if constant:
        R.add("")
        R.add("No index for " + "; ".join(constant) + ".")
    R.add("")
    prefix = folder
    for name in (f"{prefix}_indices.png", f"{prefix}_morris.png", f"{prefix}_convergence.png"):
        if name in R.figures:
            R.figure(name)
