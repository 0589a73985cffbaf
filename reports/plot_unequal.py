"""Figures of the bundles of unequal motor units (issue 20; docs/model.md section 16), from the
folders `famvr reproduce` writes in OUT/unequal_units/NAME/ (one per variant of
studies-data/unequal_units.json). Called by plot.py:

    plot_unequal.plot(folder, fig_dir) -> {png name: caption}

Reads famvr's CSV/JSON only (through report_unequal's reader); computes nothing of the physics.
"""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

import report_unequal  # noqa: E402
from _common import num  # noqa: E402
from figure_save import save_figure  # noqa: E402

TYPE_CODES = {"none": 0, "dwell": 1, "jump decrease": 2, "jump increase": 3}


def _surface(ax, fig, values, durations, ranges, label, vmin, vmax, log, cmap="viridis"):
    z = [[values.get((d, a), math.nan) for d in durations] for a in ranges]
    norm = LogNorm(vmin=vmin, vmax=vmax) if log else None
    mesh = ax.pcolormesh(durations, ranges, z, shading="nearest", cmap=cmap, norm=norm,
                         vmin=None if norm else vmin, vmax=None if norm else vmax)
    fig.colorbar(mesh, ax=ax, label=label)
    ax.set_xscale("log")
    ax.set_xlabel("lift duration [s]")
    ax.set_ylabel("lift range dtheta [deg]")


def plot(folder, fig_dir):
    import os

    captions = {}
    data = report_unequal.load(folder)
    if not data:
        print("plot_unequal.py: no unequal_units/ variants, skipping")
        return captions
    os.makedirs(fig_dir, exist_ok=True)
    variants = list(data)
    rows_all = [r for e in data.values() for r in e["rows"]]
    durations = sorted({num(r[report_unequal.D_KEY]) for r in rows_all})
    ranges = sorted({num(r[report_unequal.R_KEY]) for r in rows_all})

    # 1. Efficiency and IAE surfaces: rows = (metric, scheme), columns = variants.
    panels = [("efficiency", "batch", "efficiency eta [-]", False), ("efficiency", "orderly", "efficiency eta [-]", False),
              ("IAE_rad_s", "batch", "IAE [rad s]", True), ("IAE_rad_s", "orderly", "IAE [rad s]", True)]
    fig, axes = plt.subplots(len(panels), len(variants), figsize=(5.4 * len(variants), 4.2 * len(panels)),
                             squeeze=False)
    for row, (metric, scheme, label, log) in enumerate(panels):
        values = [num(r[metric]) for r in rows_all if r["scheme"] == scheme]
        values = [v for v in values if not math.isnan(v) and (v > 0 or not log)]
        if not values:
            continue
        vmin, vmax = min(values), max(values)
        for col, v in enumerate(variants):
            ax = axes[row][col]
            _surface(ax, fig, report_unequal.grid(data[v]["rows"], scheme, metric), durations, ranges, label, vmin,
                     vmax, log)
            chat = [(num(r[report_unequal.D_KEY]), num(r[report_unequal.R_KEY]))
                    for r in data[v]["rows"] if r["scheme"] == scheme and r["chatter"] in ("1", "true")]
            if chat:
                ax.plot([c[0] for c in chat], [c[1] for c in chat], "rx", ms=5, label="chatter")
                ax.legend(fontsize=8, loc="upper right")
            ax.set_title(f"{v}, {scheme}: {label.split(' [')[0]}")
    fig.suptitle("Unequal motor units: one small + two large MUs (small first / large first) vs three equal MUs")
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    name = "unequal_units_surfaces.png"
    save_figure(fig, fig_dir, name, captions, ("Bundles of unequal MUs on the Figure 11 grid (c_SF = 1.1): efficiency (top two rows, batch "
                      "and orderly) and IAE (bottom two rows, log color scale) for one small and two large MUs "
                      "recruited smallest first and largest first, and for three equal MUs of the same total "
                      "blocked force; one color scale per row; red crosses mark chattering runs."))

    # 2. Efficiency ratio to the equal bundle (batch): where each order wins.
    if "equal" in data:
        others = [v for v in variants if v != "equal"]
        fig, axes = plt.subplots(1, len(others), figsize=(6 * len(others), 4.6), squeeze=False)
        base = report_unequal.grid(data["equal"]["rows"], "batch", "efficiency")
        ratios = {}
        for v in others:
            g = report_unequal.grid(data[v]["rows"], "batch", "efficiency")
            ratios[v] = {k: g[k] / base[k] for k in g if k in base and base[k] > 0}
        all_r = [x for r in ratios.values() for x in r.values() if not math.isnan(x) and x > 0]
        span = max(abs(math.log(min(all_r))), abs(math.log(max(all_r)))) if all_r else 1.0
        for col, v in enumerate(others):
            ax = axes[0][col]
            _surface(ax, fig, ratios[v], durations, ranges, "efficiency / efficiency of equal MUs [-]",
                     math.exp(-span), math.exp(span), True, cmap="RdBu")
            ax.set_title(f"batch: {v} / equal")
        fig.tight_layout()
        name = "unequal_units_ratio.png"
        save_figure(fig, fig_dir, name, captions, ("Efficiency of the unequal bundle divided by that of three equal MUs (batch, log color "
                          "scale centred at 1): blue where the unequal bundle is more efficient."))

    # 3. Transition map of each bundle: scheme x scenario, colored by the row's type.
    maps = {v: e["map"] for v, e in data.items() if "map" in e}
    if maps:
        fig, axes = plt.subplots(1, len(maps), figsize=(5.2 * len(maps), 5.2), squeeze=False)
        for col, (v, m) in enumerate(maps.items()):
            ax = axes[0][col]
            schemes = sorted({r["scheme"] for r in m["rows"]}, key=lambda s: s != "batch")
            scenarios = list(dict.fromkeys(r["scenario"] for r in m["rows"]))
            z = [[math.nan] * len(schemes) for _ in scenarios]
            for r in m["rows"]:
                key = r["discontinuity_type"] + ("" if r["direction"] in ("none", "mixed") else " " + r["direction"])
                z[scenarios.index(r["scenario"])][schemes.index(r["scheme"])] = TYPE_CODES.get(key, 4)
                label = "\n".join(f"{t['jump_N']:+.1f} N" if t["discontinuity_type"] != "none" else "-"
                                  for t in r["transitions"])
                ax.text(schemes.index(r["scheme"]), scenarios.index(r["scenario"]), label, ha="center",
                        va="center", fontsize=7)
            ax.imshow(z, cmap="Pastel1", vmin=0, vmax=8, aspect="auto")
            ax.set_xticks(range(len(schemes)), schemes)
            ax.set_yticks(range(len(scenarios)), scenarios)
            ax.set_title(f"{v}: jump per transition")
        fig.suptitle("Transition map (eps = 0.15): colors none / dwell / jump down / jump up / mixed")
        fig.tight_layout()
        name = "unequal_units_transition_map.png"
        save_figure(fig, fig_dir, name, captions, ("Transition map of each bundle (docs/model.md section 9 with each MU's own model, "
                          "eps = 0.15, c_SF = 1): the output-force jump at each recruitment transition k -> k+1 for "
                          "batch and orderly and the eight controller-model scenarios."))
    return captions
