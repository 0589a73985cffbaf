"""Figures of a `famvr gsa` output folder (issue 14): S1 and ST bars with their 95 % intervals per
output, Morris mu*-sigma, the convergence of the indices with N, and (a "second_order" study) a heat
map of the pair indices S_ij.

    import plot_gsa
    captions = plot_gsa.plot_gsa("reports/out/gsa_lift", "reports/out/figures", prefix="gsa_lift")

Reads only indices.json and convergence.csv (famvr's files); returns {png name: caption}. Needs matplotlib.
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from _common import num, read_csv, read_json, short  # noqa: E402
from figure_save import save_figure  # noqa: E402


def _runs(j):
    return j.get("runs") or [""]


def _select(entries, run, output):
    return [e for e in entries if e.get("run", "") == run and e["output"] == output]


def _save(fig, fig_dir, name, captions, caption):
    save_figure(fig, fig_dir, name, captions, caption, dpi=110)
    print(f"plot_gsa.py: wrote {os.path.join(fig_dir, name)}")


def sobol_bars(j, fig_dir, prefix, captions):
    runs, outputs = _runs(j), j["outputs"]
    fig, axes = plt.subplots(len(runs), len(outputs), figsize=(2.7 * len(outputs) + 1, 2.8 * len(runs) + 0.6),
                             squeeze=False)
    for r, run in enumerate(runs):
        for o, output in enumerate(outputs):
            ax = axes[r][o]
            sel = _select(j["indices"], run, output)
            xs = range(len(sel))
            if not sel:  # a constant output: no index (indices.json's warnings)
                ax.text(0.5, 0.5, "constant output,\nno index", ha="center", va="center", fontsize=8,
                        transform=ax.transAxes)
            for offset, key, color in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
                vals = [num(e[key]) for e in sel]
                lo = [max(0.0, v - num(e[key + "_low"])) if not math.isnan(v) else 0 for v, e in zip(vals, sel)]
                hi = [max(0.0, num(e[key + "_high"]) - v) if not math.isnan(v) else 0 for v, e in zip(vals, sel)]
                ax.bar([x + offset for x in xs], [0 if math.isnan(v) else v for v in vals], 0.4, yerr=[lo, hi],
                       color=color, capsize=2, label=key)
            ax.set_xticks(list(xs))
            ax.set_xticklabels([short(e["factor"]) for e in sel], rotation=60, fontsize=7)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_title(f"{output}" + (f" [{run}]" if run else ""), fontsize=8)
            ax.grid(axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"Sobol' indices, N = {j['N']} (bars: 95 % bootstrap intervals)", fontsize=10)
    fig.tight_layout()
    _save(fig, fig_dir, f"{prefix}_indices.png", captions,
          f"First-order (S1) and total (ST) Sobol' indices of every output with respect to each factor "
          f"(Saltelli design, N = {j['N']}, seed {j['seed']}); bars are 95 % bootstrap intervals.")


def morris_scatter(j, fig_dir, prefix, captions):
    runs, outputs = _runs(j), j["outputs"]
    fig, axes = plt.subplots(len(runs), len(outputs), figsize=(2.9 * len(outputs) + 1, 2.8 * len(runs) + 0.6),
                             squeeze=False)
    for r, run in enumerate(runs):
        for o, output in enumerate(outputs):
            ax = axes[r][o]
            for e in _select(j["indices"], run, output):
                ax.scatter(num(e["mu_star"]), num(e["sigma"]), s=14)
                ax.annotate(short(e["factor"]), (num(e["mu_star"]), num(e["sigma"])), fontsize=7)
            ax.set_xlabel("mu*", fontsize=8)
            ax.set_ylabel("sigma", fontsize=8)
            ax.set_title(f"{output}" + (f" [{run}]" if run else ""), fontsize=8)
            ax.grid(alpha=0.3)
    fig.suptitle(f"Morris screening: r = {j['trajectories']} trajectories, p = {j['levels']} levels", fontsize=10)
    fig.tight_layout()
    _save(fig, fig_dir, f"{prefix}_morris.png", captions,
          "Morris screening: mean absolute elementary effect mu* against its standard deviation sigma "
          "(large sigma: nonlinear or interacting).")


def convergence(j, folder, fig_dir, prefix, captions):
    path = os.path.join(folder, "convergence.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    sobol = j["method"] == "sobol"
    size, key = ("N", "ST") if sobol else ("trajectories", "mu_star")
    runs, outputs = _runs(j), j["outputs"]
    fig, axes = plt.subplots(len(runs), len(outputs), figsize=(2.7 * len(outputs) + 1, 2.6 * len(runs) + 0.6),
                             squeeze=False, sharex=True)
    for r, run in enumerate(runs):
        for o, output in enumerate(outputs):
            ax = axes[r][o]
            sel = [x for x in rows if x.get("run", "") == run and x["output"] == output]
            for factor in dict.fromkeys(x["factor"] for x in sel):
                pts = [x for x in sel if x["factor"] == factor]
                ax.plot([int(x[size]) for x in pts], [num(x[key]) for x in pts], "o-", ms=3, label=short(factor))
            ax.set_xscale("log", base=2)
            ax.set_title(f"{output}" + (f" [{run}]" if run else ""), fontsize=8)
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=6)
    fig.suptitle(f"convergence of {key} with {size}", fontsize=10)
    fig.tight_layout()
    _save(fig, fig_dir, f"{prefix}_convergence.png", captions,
          f"Convergence of {key} at {size}/8, {size}/4, {size}/2 and {size}: the estimates settle as the design grows.")


def second_order_map(j, fig_dir, prefix, captions):
    entries = j.get("indices2") or []
    if not entries:
        return
    runs, outputs = _runs(j), j["outputs"]
    factors = sorted({e["factor"] for e in j["indices"]} | {e[k] for e in entries for k in ("factor_i", "factor_j")},
                     key=list(j["factors"]).index)
    where = {f: i for i, f in enumerate(factors)}
    fig, axes = plt.subplots(len(runs), len(outputs), figsize=(2.9 * len(outputs) + 1, 2.8 * len(runs) + 0.6),
                             squeeze=False)
    for r, run in enumerate(runs):
        for o, output in enumerate(outputs):
            ax = axes[r][o]
            grid = [[math.nan] * len(factors) for _ in factors]
            for e in _select(entries, run, output):
                i, k = where[e["factor_i"]], where[e["factor_j"]]
                grid[i][k] = grid[k][i] = num(e["S2"])
            image = ax.imshow(grid, cmap="viridis", vmin=0.0)
            top = max([v for row in grid for v in row if not math.isnan(v)] + [0.0])
            for i in range(len(factors)):
                for k in range(len(factors)):
                    if not math.isnan(grid[i][k]):
                        ax.text(k, i, f"{grid[i][k]:.2f}", ha="center", va="center", fontsize=6,
                                color="k" if grid[i][k] > 0.6 * top else "w")
            ax.set_xticks(range(len(factors)))
            ax.set_yticks(range(len(factors)))
            ax.set_xticklabels([short(f) for f in factors], rotation=60, fontsize=7)
            ax.set_yticklabels([short(f) for f in factors], fontsize=7)
            ax.set_title(f"{output}" + (f" [{run}]" if run else ""), fontsize=8)
            fig.colorbar(image, ax=ax, shrink=0.8)
    fig.suptitle(f"second-order Sobol' indices S_ij, N = {j['N']}", fontsize=10)
    fig.tight_layout()
    _save(fig, fig_dir, f"{prefix}_second_order.png", captions,
          "Second-order Sobol' indices S_ij (Saltelli 2002, as SALib's calc_second_order): the share of the "
          "variance due to the interaction of factors i and j alone; intervals in indices2.csv.")


def plot_gsa(folder, fig_dir, prefix="gsa"):
    """Draws the figures of one famvr gsa output folder into fig_dir; returns {name: caption}."""
    captions = {}
    path = os.path.join(folder, "indices.json")
    if not os.path.exists(path):
        print(f"plot_gsa.py: no {path}, skipping")
        return captions
    j = read_json(path)
    os.makedirs(fig_dir, exist_ok=True)
    if j["method"] == "sobol":
        sobol_bars(j, fig_dir, prefix, captions)
        second_order_map(j, fig_dir, prefix, captions)
    else:
        morris_scatter(j, fig_dir, prefix, captions)
    convergence(j, folder, fig_dir, prefix, captions)
    return captions


def register(reg):
    """reports/plot.py's hook: a famvr gsa output folder (indices.csv) is one kind of folder."""
    reg("gsa", lambda d: os.path.exists(os.path.join(d, "indices.csv")),
        lambda F, d: F.captions.update(plot_gsa(d, F.fig_dir, prefix=os.path.basename(os.path.normpath(d)))))
