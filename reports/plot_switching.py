"""Figures of the anti-chatter comparison (issue 18; docs/model.md section 12), from the files of
`famvr anti-chatter --out OUT/anti_chatter` and `famvr tune-csf` (OUT/csf_design). Called by plot.py:

    plot_switching.plot(out_dir, fig_dir) -> {png name: caption}

Reads famvr's CSV/JSON only; computes nothing of the physics.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RULE_STYLES = {
    "none": ("0.4", "x"),
    "c_SF": ("tab:blue", "o"),
    "hysteresis": ("tab:orange", "s"),
    "dwell": ("tab:green", "^"),
}
# One aggregation for the figures and the report (reports/report_switching.py).
from _common import num, read_csv  # noqa: E402
from report_switching import _aggregate as _report_aggregate  # noqa: E402


def _style(rule, i):
    if rule in RULE_STYLES:
        return RULE_STYLES[rule]
    return (["tab:red", "tab:purple", "tab:brown", "tab:pink"][i % 4], "D")


def aggregate(rows, near_free_strain):
    """(s_eps, scheme, rule) -> chatter count, reversals, mean IAE, mean efficiency, max error over
    the evaluation members that are (or are not) near the free strain: report_switching's table."""
    return _report_aggregate(rows, near_free_strain)


def plot(out_dir, fig_dir):
    captions = {}
    folder = os.path.join(out_dir, "anti_chatter")
    if not os.path.exists(os.path.join(folder, "anti_chatter.csv")):
        print("plot_switching.py: no anti_chatter/, skipping the anti-chatter figures")
        return captions
    os.makedirs(fig_dir, exist_ok=True)
    curves = read_csv(os.path.join(folder, "design_curves.csv"))
    rows = read_csv(os.path.join(folder, "anti_chatter.csv"))
    schemes = sorted({r["scheme"] for r in curves}, key=lambda s: s != "batch")
    rules = list(dict.fromkeys(r["rule"] for r in curves))

    # 1. Design curves: each rule's required value vs s_eps, c_SF on its own axis beside h and t_d.
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    panels = [("c_SF", "required c_SF [-]"), ("hysteresis", "required hysteresis h [-]"),
              ("min_dwell_s", "required minimum dwell t_d [s]")]
    csf_design = os.path.join(out_dir, "csf_design", "csf_curve.csv")
    for ax, (variable, label) in zip(axes, panels):
        for i, rule in enumerate(rules):
            for scheme in schemes:
                sel = [r for r in curves if r["rule"] == rule and r["scheme"] == scheme and r["variable"] == variable]
                if not sel:
                    continue
                color, marker = _style(rule, i)
                ls = "-" if scheme == "batch" else "--"
                xs = [num(r["s_eps"]) for r in sel]
                ys = [num(r["required_value"]) for r in sel]
                ax.plot(xs, ys, marker=marker, ls=ls, color=color, label=f"{rule}, {scheme}")
                miss = [num(r["s_eps"]) for r in sel if r["chatter_free_in_range"] != "1"]
                if miss:
                    ax.plot(miss, [0] * len(miss), "rx", ms=9)
        if variable == "c_SF" and os.path.exists(csf_design):
            ref = [r for r in read_csv(csf_design) if r.get("chatter_free_in_range") == "1"]
            ax.plot([num(r["s_eps"]) for r in ref], [num(r["required_c_SF"]) for r in ref], ":", color="0.3",
                    label="tune-csf (studies-data/tune_csf.json)")
        ax.set_xlabel("controller free-strain scale s_eps [-]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_title("(a) c_SF", fontsize=10)
    axes[1].set_title("(b) hysteresis band on de-recruitment (X2)", fontsize=10)
    axes[2].set_title("(c) minimum dwell before a down-switch (X4)", fontsize=10)
    fig.suptitle("Design curves: the smallest chatter-free value of each rule on the design set "
                 "(red x: none in range)")
    fig.tight_layout()
    name = "anti_chatter_design.png"
    fig.savefig(os.path.join(fig_dir, name), dpi=110)
    plt.close(fig)
    captions[name] = ("Design curves of the anti-chatter rules: for each controller free-strain scale s_eps the "
                      "smallest c_SF, hysteresis h and minimum dwell t_d (and combinations) for which no lift of "
                      "the design set chatters (bisection of tune-csf); solid batch, dashed orderly.")

    # 2. Comparison at the design values: reversals, IAE, efficiency, max error vs s_eps.
    table = aggregate(rows, near_free_strain=False)
    all_rules = ["none"] + rules
    metrics = [("reversals", "reversals (sum over the set) [-]"), ("IAE", "mean IAE [rad s]"),
               ("efficiency", "mean efficiency [-]"), ("max_error", "max |error| [deg]")]
    fig, axes = plt.subplots(len(schemes), len(metrics), figsize=(18, 4.2 * len(schemes)), squeeze=False)
    for si, scheme in enumerate(schemes):
        for mi, (metric, label) in enumerate(metrics):
            ax = axes[si][mi]
            for i, rule in enumerate(all_rules):
                keys = sorted(k for k in table if k[1] == scheme and k[2] == rule)
                if not keys:
                    continue
                color, marker = _style(rule, i - 1)
                ax.plot([k[0] for k in keys], [table[k][metric] for k in keys], marker=marker, color=color,
                        label=rule)
                bad = [k for k in keys if table[k]["chatter"] > 0]
                ax.plot([k[0] for k in bad], [table[k][metric] for k in bad], "o", mfc="none", mec="red", ms=11)
            ax.set_title(f"{scheme}: {metric}", fontsize=10)
            ax.set_xlabel("s_eps [-]")
            ax.set_ylabel(label)
            if metric == "reversals":
                ax.set_yscale("symlog")
            ax.grid(alpha=0.3)
            if mi == 0:
                ax.legend(fontsize=7)
    fig.suptitle("Each rule at its design value on the evaluation set without the near-free-strain lift "
                 "(red circles: some lift chatters)")
    fig.tight_layout()
    name = "anti_chatter_comparison.png"
    fig.savefig(os.path.join(fig_dir, name), dpi=110)
    plt.close(fig)
    captions[name] = ("The rules at their design values versus s_eps, batch (top) and orderly (bottom): reversals, "
                      "mean IAE, mean efficiency and max error over the 0 -> 36 deg lift and the Figure 11 subset; "
                      "'none' is c_SF = 1, h = 0, t_d = 0.")
    for name, caption in captions.items():
        print(f"plot_switching.py: wrote {os.path.join(fig_dir, name)}")
    return captions
