#!/usr/bin/python3
"""Figures of the uncertainty parts (issue 15) from a famvr output folder.

Three kinds of folders, registered with reports/plot.py (register() below):
  famvr robust-csf            chatter probability vs c_SF with Wilson intervals, the robust c_SF and its cost
  famvr transition-risk       static jump-up risk vs strain, both schemes, a few c_SF (X19)
  famvr plan-characterization static safe c_SF vs the number of characterization points and the noise
plot_uncertainty(out_dir, fig_dir) draws those found in out_dir's robust_csf/, transition_risk/ and
plan/ (a famvr reproduce folder) and returns {png name: caption}. Reads famvr's files only; computes
no physics.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from _common import num, read_csv, read_json  # noqa: E402
from figure_save import save_figure  # noqa: E402


def _save(fig, fig_dir, name, caption, captions):
    save_figure(fig, fig_dir, name, captions, caption, label="plot_uq.py")


def robust_csf(folder, fig_dir, captions):
    if not os.path.exists(os.path.join(folder, "chatter_vs_csf.csv")):
        return
    rows = read_csv(os.path.join(folder, "chatter_vs_csf.csv"))
    meta = read_json(os.path.join(folder, "robust_csf.json"))
    c = [num(r["c_SF"]) for r in rows]
    p = [num(r["p_chatter"]) for r in rows]
    lo = [num(r["p_low"]) for r in rows]
    hi = [num(r["p_high"]) for r in rows]
    alpha = meta["inputs"]["alpha"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    ax = axes[0]
    ax.fill_between(c, lo, hi, color="tab:blue", alpha=0.25, label="Wilson 95 % interval over the draws (X17)")
    ax.plot(c, p, "o-", color="tab:blue", label="P(chatter): draws on which some lift chatters")
    if rows and "p_upper_cp" in rows[0]:
        ax.plot(c, [num(r["p_upper_cp"]) for r in rows], "v--", color="tab:orange",
                label="one-sided 95 % Clopper-Pearson bound (X18's decision)")
    ax.axhline(alpha, color="tab:red", ls=":", label=f"alpha = {alpha:g}")
    if meta.get("robust_c_SF") is not None:
        ax.axvline(meta["robust_c_SF"], color="tab:red", label=f"robust c_SF = {meta['robust_c_SF']:.4g} (X18)")
    det = meta["deterministic"].get("c_SF")
    if det is not None:
        ax.axvline(det, color="0.4", ls="--", label=f"deterministic (tune-csf) = {det:.4g}")
    ax.set_xlabel("c_SF [-]")
    ax.set_ylabel("P(chatter) [-]")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"{meta['inputs']['draws']} plants drawn from the fit x {meta['inputs']['trajectories']} lifts",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax = axes[1]
    ax.plot(c, [num(r["mean_efficiency"]) for r in rows], "o-", color="tab:green")
    ax.set_xlabel("c_SF [-]")
    ax.set_ylabel("mean efficiency [-]", color="tab:green")
    ax2 = ax.twinx()
    ax2.plot(c, [num(r["mean_IAE_rad_s"]) for r in rows], "s--", color="tab:purple")
    ax2.set_ylabel("mean IAE [rad s]", color="tab:purple")
    if meta.get("robust_c_SF") is not None:
        ax.axvline(meta["robust_c_SF"], color="tab:red")
    ax.set_title("cost of the safety factor over the same draws", fontsize=10)
    ax.grid(alpha=0.3)
    fig.suptitle("Robust c_SF for the fit of data/latex_characterization.csv")
    fig.tight_layout()
    _save(fig, fig_dir, "robust_csf.png",
          "Chatter probability versus c_SF over plants drawn from the fit's covariance (controller on the nominal "
          "fit; a draw chatters when any of its lifts does), its Wilson 95 % band over the draws, the one-sided "
          "Clopper-Pearson bound, the robust c_SF (smallest c_SF whose Clopper-Pearson bound is <= alpha) and the "
          "deterministic tune-csf answer; right: mean efficiency and IAE at each c_SF.", captions)


def transition_risk(folder, fig_dir, captions):
    path = os.path.join(folder, "transition_risk.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    csfs = sorted({r["c_SF"] for r in rows}, key=float)
    sized = bool(rows) and "p_jump_up_above" in rows[0]
    fig, axes = plt.subplots(2 if sized else 1, 2, figsize=(13, 9 if sized else 4.8), sharex=True, squeeze=False)
    for col, scheme in enumerate(("batch", "orderly")):
        ax = axes[0][col]
        for i, c in enumerate(csfs):
            for k, ls in (("1", "-"), ("2", "--")):
                sel = [r for r in rows if r["scheme"] == scheme and r["c_SF"] == c and r["from"] == k]
                if not sel:
                    continue
                strain = [num(r["strain"]) for r in sel]
                if sized:
                    ax.plot(strain, [num(r["p_jump_up"]) for r in sel], ls=":", color=f"C{i}", alpha=0.5, lw=1)
                    ax.plot(strain, [num(r["p_jump_up_above"]) for r in sel], ls=ls, color=f"C{i}",
                            label=f"c_SF = {float(c):g}, {k} -> {int(k) + 1}")
                    axes[1][col].plot(strain, [num(r["jump_p95_N"]) for r in sel], ls=ls, color=f"C{i}",
                                      label=f"c_SF = {float(c):g}, {k} -> {int(k) + 1}")
                else:
                    ax.plot(strain, [num(r["p_jump_up"]) for r in sel], ls=ls, color=f"C{i}",
                            label=f"c_SF = {float(c):g}, {k} -> {int(k) + 1}")
        ax.set_title(scheme, fontsize=10)
        ax.grid(alpha=0.3)
        if sized:
            axes[1][col].axhline(0.0, color="0.3", lw=0.8)
            axes[1][col].set_xlabel("strain [-]")
            axes[1][col].grid(alpha=0.3)
        else:
            ax.set_xlabel("strain [-]")
    axes[0][0].set_ylabel("P(jump up > threshold) [-] (dotted: any jump up)" if sized else "P(jump up) [-]")
    axes[0][1].legend(fontsize=7, ncol=2)
    if sized:
        axes[1][0].set_ylabel("95th percentile of the jump [N]")
    fig.suptitle("Static chatter risk of the fit's uncertainty (X19): jump-up probability and size at each transition")
    fig.tight_layout()
    _save(fig, fig_dir, "transition_risk.png",
          "Probability that a recruitment transition jumps up by more than the threshold (1 % of the state's F_max "
          "unless --min-jump-N; dotted: any jump up) for plants drawn from the fit, versus strain, batch and "
          "orderly, transitions 1 -> 2 (solid) and 2 -> 3 (dashed), for a few c_SF; below: the 95th percentile "
          "of the signed jump [N].", captions)


def plan(folder, fig_dir, captions):
    path = os.path.join(folder, "plan.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    scales = sorted({r["noise_scale"] for r in rows}, key=float)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for i, s in enumerate(scales):
        sel = [r for r in rows if r["noise_scale"] == s]
        points = sorted({int(r["points"]) for r in sel})
        med = []
        for n in points:
            vals = sorted(num(r["static_safe_c_SF"]) for r in sel if int(r["points"]) == n)
            ax.plot([n] * len(vals), vals, ".", color=f"C{i}", alpha=0.5)
            med.append(vals[len(vals) // 2])
        ax.plot(points, med, "o-", color=f"C{i}",
                label=f"noise x {float(s):g} ({float(sel[0]['force_sigma_N']):g} N, {float(sel[0]['strain_sigma']):g})")
    ax.set_xscale("log")
    ax.set_xlabel("characterization points per curve")
    ax.set_ylabel("static safe c_SF [-]")
    ax.set_title("How much to measure: safe c_SF vs lab points (median of replicates)", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, fig_dir, "plan_characterization.png",
          "Planning the lab work: the smallest c_SF whose static jump-up probability (one-sided Clopper-Pearson "
          "bound, coefficients drawn from a multivariate t, X24; over schemes and the lift's transitions) is at "
          "most alpha, versus the number of synthetic characterization "
          "points, for three noise levels (dots: replicate data sets).", captions)


def plot_uncertainty(out_dir, fig_dir):
    captions = {}
    os.makedirs(fig_dir, exist_ok=True)
    for step, sub in ((robust_csf, "robust_csf"), (transition_risk, "transition_risk"), (plan, "plan")):
        step(os.path.join(out_dir, sub), fig_dir, captions)
    return captions


def register(reg):
    """reports/plot.py's hook: the folders of famvr robust-csf, transition-risk and plan-characterization."""
    for name, marker, step in (("robust-csf", "chatter_vs_csf.csv", robust_csf),
                               ("transition-risk", "transition_risk.csv", transition_risk),
                               ("plan-characterization", "plan.csv", plan)):
        reg(name, lambda d, m=marker: os.path.exists(os.path.join(d, m)),
            lambda F, d, f=step: f(d, F.fig_dir, F.captions))
