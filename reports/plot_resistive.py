"""Figures of the resistive forces of compressed MUs (issue 30; docs/model.md section 17), from the
folder `famvr reproduce` writes in OUT/resistive/ (read through report_resistive's reader). plot.py
loads it as an extension:

    register(register_kind)          # the "resistive" kind of folder (it holds resistive.json)
    plot(folder, fig_dir) -> {png name: caption}

Reads famvr's CSV/JSON only; computes nothing of the physics.
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

import report_resistive  # noqa: E402
from _common import num, read_csv  # noqa: E402
from figure_save import save_figure  # noqa: E402

STATE_COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink"]
RUN_STYLE = {"fixed_end_modelled": ("tab:blue", "-"), "fixed_end_ignored": ("tab:red", "-"),
             "tendon": ("k", "--")}


def _force_strain(data, fig_dir, captions):
    fs = data["force_strain"]
    if not {"fixed_end", "tendon"} <= set(fs):
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    for ax, scheme in zip(axes, ("batch", "orderly")):
        for mounting, ls in (("fixed_end", "-"), ("tendon", "--")):
            c = report_resistive.curve(fs[mounting], scheme)
            strains = [p["strain"] for p in c["points"]]
            for n in range(len(c["state_free_strain"])):
                top = [p["states"][n]["highest_force_N"] if p["states"][n].get("produced") else math.nan
                       for p in c["points"]]
                ax.plot(strains, top, ls, color=STATE_COLORS[n % len(STATE_COLORS)],
                        label=f"state {n + 1}, {mounting.replace('_', ' ')}")
            for n, e in enumerate(c["state_free_strain"]):
                ax.plot([e], [0], "o" if mounting == "fixed_end" else "s", mfc="none",
                        color=STATE_COLORS[n % len(STATE_COLORS)])
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("bundle strain eps [-]")
        ax.set_title(f"{scheme}, corrected controller")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("highest force of the state [N]")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, fig_dir, "resistive_force_strain.png", captions,
                "Force-strain space of a fixed-end bundle (solid; the vented MUs resist, X25-X26) and a tendon "
                "bundle (dashed; R = 0): the highest force of each recruitment state, its MUs at P_sys, against the "
                "bundle strain; markers at each state's free strain (circles fixed end, squares tendon).")


def _fig10(folder, data, fig_dir, captions):
    s = data["fig10"]
    if not s:
        return
    fig, axes = plt.subplots(2, 2, figsize=(12, 6.4), sharex=True)
    for col, scheme in enumerate(("batch", "orderly")):
        for run in s["runs"]:
            if run["scheme"] != scheme:
                continue
            variant = run["name"][len(scheme) + 1:]
            color, ls = RUN_STYLE.get(variant, ("0.5", ":"))
            rows = read_csv(os.path.join(folder, "fig10", run["csv"]))
            t = [num(r["t_s"]) for r in rows]
            axes[0][col].plot(t, [num(r["theta_deg"]) - num(r["theta_des_deg"]) for r in rows], ls, color=color,
                              lw=0.9, label=f"{variant.replace('_', ' ')} ({run['switches']['plus']} switches)")
            axes[1][col].step(t, [num(r["n_plus"]) for r in rows], ls, color=color, lw=0.9, where="post")
        axes[0][col].set_title(f"Figure 10 lift, {scheme}")
        axes[0][col].set_ylabel("theta - theta_des [deg]")
        axes[0][col].legend(fontsize=7)
        axes[1][col].set_ylabel("active MUs, + bundle")
        axes[1][col].set_xlabel("t [s]")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, fig_dir, "resistive_fig10.png", captions,
                "The Figure 10 lift (0 -> 42 deg, corrected controller, c_SF = 1) with a fixed-end bundle whose "
                "controller models the resistance (blue) or ignores it (red), and with a tendon bundle (black, "
                "dashed): tracking error (top) and recruitment state of the + bundle (bottom).")


def _fig11(data, fig_dir, captions):
    g = data["fig11"]
    variants = [v for v in report_resistive.VARIANTS if v in g]
    if not variants:
        return
    rows_all = [r for v in variants for r in g[v]]
    durations = sorted({num(r[report_resistive.D_KEY]) for r in rows_all})
    ranges = sorted({num(r[report_resistive.R_KEY]) for r in rows_all})
    panels = [("efficiency", "efficiency eta [-]", False), ("IAE_rad_s", "IAE [rad s]", True),
              ("max_bulge_mm", "largest bulge X29 [mm]", False)]
    fig, axes = plt.subplots(len(panels), len(variants), figsize=(5.2 * len(variants), 4.0 * len(panels)),
                             squeeze=False)
    for row, (metric, label, log) in enumerate(panels):
        values = [num(r[metric]) for r in rows_all if r["scheme"] == "batch" and metric in r]
        values = [v for v in values if not math.isnan(v) and (v > 0 or not log)]
        for col, v in enumerate(variants):
            ax = axes[row][col]
            ax.set_title(f"{v.replace('_', ' ')}, batch: {label.split(' [')[0]}", fontsize=9)
            if not values or metric not in g[v][0]:
                ax.text(0.5, 0.5, "R = 0: no bulge", ha="center", va="center", transform=ax.transAxes)
                ax.set_axis_off()
                continue
            grid = report_resistive._grid(g[v], "batch", metric)
            z = [[grid.get((d, a), math.nan) for d in durations] for a in ranges]
            norm = LogNorm(vmin=min(values), vmax=max(values)) if log else None
            mesh = ax.pcolormesh(durations, ranges, z, shading="nearest", norm=norm,
                                 vmin=None if log else min(values), vmax=None if log else max(values))
            fig.colorbar(mesh, ax=ax, label=label)
            chat = [(num(r[report_resistive.D_KEY]), num(r[report_resistive.R_KEY])) for r in g[v]
                    if r["scheme"] == "batch" and r["chatter"] in ("1", "true")]
            if chat:
                ax.plot([c[0] for c in chat], [c[1] for c in chat], "rx", ms=6, label="chatter")
                ax.legend(fontsize=7, loc="upper right")
            ax.set_xscale("log")
            ax.set_xlabel("lift duration [s]")
            ax.set_ylabel("lift range dtheta [deg]")
    fig.tight_layout()
    save_figure(fig, fig_dir, "resistive_fig11.png", captions,
                "The Figure 11 grid (batch, c_SF = 1.1) for a fixed-end bundle with the resistance modelled and "
                "ignored by the controller and for a tendon bundle: efficiency, IAE (log color scale) and the "
                "largest bulge of a compressed MU (X29); one color scale per row; red crosses mark chattering lifts.")


def plot(folder, fig_dir):
    captions = {}
    data = report_resistive.load(folder)
    if data is None:
        return captions
    os.makedirs(fig_dir, exist_ok=True)
    _force_strain(data, fig_dir, captions)
    _fig10(folder, data, fig_dir, captions)
    _fig11(data, fig_dir, captions)
    return captions


def register(register_kind):
    register_kind("resistive", lambda d: os.path.exists(os.path.join(d, "resistive.json")),
                  lambda F, d: F.captions.update(plot(d, F.fig_dir)))
