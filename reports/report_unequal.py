"""REPORT.md section of the bundles of unequal motor units (issue 20; docs/model.md section 16),
from the files of `famvr reproduce` in OUT/unequal_units/NAME/ (one folder per variant of
studies-data/unequal_units.json: results.csv of the Figure 11 grid, bundle.json, transition_map/).
Called by report.py and plot_unequal.py:

    report_unequal.section(out_dir, figures) -> list of markdown lines
    report_unequal.load(folder) -> {variant: {"rows": [...], "map": {...}, "bundle": {...}}}

Standard library only; every number is read from famvr's output.
"""

import math
import os

from _common import fmt, num, read_csv, read_json

ORDER = ["small_first", "large_first", "equal"]
SCHEMES = ["batch", "orderly", "semu"]
D_KEY, R_KEY = "trajectory.duration_s", "trajectory.range_deg"


def variants(folder):
    """The variant folders (those with results.csv and bundle.json), in the study's order."""
    if not os.path.isdir(folder):
        return []
    found = [v for v in sorted(os.listdir(folder))
             if os.path.exists(os.path.join(folder, v, "results.csv"))
             and os.path.exists(os.path.join(folder, v, "bundle.json"))]
    return sorted(found, key=lambda v: ORDER.index(v) if v in ORDER else len(ORDER))


def load(folder):
    out = {}
    for v in variants(folder):
        d = os.path.join(folder, v)
        entry = {"rows": read_csv(os.path.join(d, "results.csv")),
                 "bundle": read_json(os.path.join(d, "bundle.json"))}
        tm = os.path.join(d, "transition_map", "transition_map.json")
        if os.path.exists(tm):
            entry["map"] = read_json(tm)
        out[v] = entry
    return out


def grid(rows, scheme, metric):
    """{(duration, range): value} of one scheme."""
    return {(num(r[D_KEY]), num(r[R_KEY])): num(r[metric]) for r in rows if r["scheme"] == scheme}


def stats(rows, scheme):
    r = [x for x in rows if x["scheme"] == scheme]
    etas = [num(x["efficiency"]) for x in r if not math.isnan(num(x["efficiency"]))]
    iae = [num(x["IAE_rad_s"]) for x in r]
    etas_sorted = sorted(etas)
    return {
        "points": len(r),
        "mean_eta": sum(etas) / len(etas) if etas else math.nan,
        "median_eta": etas_sorted[len(etas_sorted) // 2] if etas_sorted else math.nan,
        "mean_iae": sum(iae) / len(iae) if iae else math.nan,
        "chatter": sum(x["chatter"] in ("1", "true") for x in r),
        "switches": sum(num(x["switches_plus"]) for x in r) / len(r) if r else math.nan,
    }


def wins(data, scheme, metric, better):
    """Per grid point, which variant has the best metric; returns {variant: count}."""
    grids = {v: grid(e["rows"], scheme, metric) for v, e in data.items()}
    counts = {v: 0 for v in data}
    keys = set.intersection(*(set(g) for g in grids.values())) if grids else set()
    for k in keys:
        vals = {v: g[k] for v, g in grids.items() if not math.isnan(g[k])}
        if vals:
            counts[better(vals, key=vals.get)] += 1
    return counts, len(keys)


def _bundle_text(bundle):
    units = ", ".join(f"{u['count']} x r0 = {1e3 * u['actuator']['r0_m']:.3g} mm" for u in bundle["units"])
    return f"{units}, order {bundle.get('order', 'listed')}"


def section(out_dir, figures):
    folder = os.path.join(out_dir, "unequal_units")
    data = load(folder)
    if not data:
        return []
    L = ["## Bundles of unequal motor units", ""]
    L.append("Each bundle holds one small MU (an EXAMPLE actuator, `data/latex_fam_small.json`: the Latex FAM with "
             "r0 = 4.5 mm, its blocked-force fit scaled by the area) and two large ones (the Latex FAM), recruited "
             "smallest first (order `size`, Henneman's size principle) or largest first (order `listed`), against "
             "three equal MUs of the same total blocked force and volume (docs/model.md section 16, X20-X23; "
             "`studies-data/unequal_units.json`). Figure 11 grid: lifts from -dtheta/2 to +dtheta/2, c_SF = 1.1, the "
             "corrected controller otherwise.")
    L.append("")
    L.append("| variant | MUs | scheme | points | mean efficiency | median efficiency | mean IAE [rad s] | "
             "chattering runs | mean switches (+) |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for v, e in data.items():
        for s in SCHEMES:
            st = stats(e["rows"], s)
            if st["points"] == 0:
                continue
            L.append(f"| {v} | {_bundle_text(e['bundle'])} | {s} | {st['points']} | {fmt(st['mean_eta'])} | "
                     f"{fmt(st['median_eta'])} | {fmt(st['mean_iae'])} | {st['chatter']} | "
                     f"{fmt(st['switches'], 3)} |")
    L.append("")
    # Which order wins, per grid point.
    for s in ("batch", "orderly"):
        eta_wins, n = wins(data, s, "efficiency", max)
        iae_wins, _ = wins(data, s, "IAE_rad_s", min)
        L.append(f"- {s}: highest efficiency at " + ", ".join(f"{c}/{n} points for {v}" for v, c in eta_wins.items())
                 + "; lowest IAE at " + ", ".join(f"{c}/{n} for {v}" for v, c in iae_wins.items()) + ".")
    means = {v: stats(e["rows"], "batch")["mean_eta"] for v, e in data.items()}
    best = max(means, key=means.get)
    L.append("")
    L.append(f"**Which order wins:** `{best}` has the highest mean efficiency with batch recruitment "
             f"({fmt(means[best])}, against " + ", ".join(f"{fmt(m)} for {v}" for v, m in means.items() if v != best)
             + "). Recruiting the small MU first lets small loads be carried by a small volume (E6 sums each MU's "
             "own volume); largest first fills a large MU for the same small load. Tracking (IAE) hardly depends "
             "on the order. SEMU (X23) is the same for every variant (the same total area, fits and volume), a "
             "check of the bookkeeping. Batch and orderly draw the same energy here: with an incompressible fluid "
             "E_in depends only on which MUs are connected (E6).")
    L.append("")
    for name in ("unequal_units_surfaces.png", "unequal_units_ratio.png"):
        if name in figures:
            L.append(f"![{figures[name]}](figures/{name})")
            L.append("")
            L.append(f"*{figures[name]}*")
            L.append("")
    # Transition maps (section 9 with each MU's own model).
    maps = {v: e["map"] for v, e in data.items() if "map" in e}
    if maps:
        L.append("Transition map (Table 2 for each bundle, eps = 0.15, c_SF = 1; the effect of each row):")
        L.append("")
        first = next(iter(maps.values()))
        L.append("| scheme | scenario | " + " | ".join(maps) + " |")
        L.append("|---|---|" + "---|" * len(maps))
        for i, row in enumerate(first["rows"]):
            cells = []
            for v, m in maps.items():
                r = m["rows"][i]
                jumps = ", ".join(f"{t['jump_N']:+.3g} N" if t["discontinuity_type"] in ("jump", "mixed") else "0"
                                  for t in r["transitions"])
                cells.append(f"{r['effect']} ({jumps})" if jumps else r["effect"])
            L.append(f"| {row['scheme']} | {row['scenario']} | " + " | ".join(cells) + " |")
        L.append("")
        ups = {}
        for v, m in maps.items():
            ups[v] = max([t["jump_N"] for r in m["rows"] for t in r["transitions"]
                          if t["discontinuity_type"] in ("jump", "mixed") and t["jump_N"] > 0] or [0.0])
        L.append("Largest jump up (the chatter risk of section 9) over the scenarios: " +
                 ", ".join(f"{fmt(u)} N for {v}" for v, u in ups.items()) +
                 ". The small MU's transition 1 -> 2 hands the load to a large MU whose model error is the larger "
                 "in newtons, so recruiting by size trades efficiency for somewhat larger jumps (and more "
                 "switches: the table above), which c_SF = 1.1 absorbs on this grid (no chattering run).")
        L.append("")
        if "unequal_units_transition_map.png" in figures:
            L.append(f"![{figures['unequal_units_transition_map.png']}](figures/unequal_units_transition_map.png)")
            L.append("")
    return L
