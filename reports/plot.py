#!/usr/bin/python3
"""Figures of any famvr output folder: `famvr plot DIR` or `/usr/bin/python3 reports/plot.py DIR`.

DIR may be a `famvr reproduce` folder (every figure of the study), a `famvr simulate` run, a 1-D or
2-D (or any) `famvr sweep` / `famvr merge` table, a `famvr tune` history, a `famvr tune-csf` curve, a
map (control-map, force-strain, sensitivity --grid) or a `famvr fit` output. Each kind of folder is
one detector and one drawing function in KINDS below; reports/plot_gsa.py and reports/plot_uq.py,
when present, add theirs through register(). Only reads famvr's files; computes nothing of the
physics. Writes DIR/figures/*.png (200 dpi; `--format pdf,svg` adds those) and
DIR/figures/figures.json (file -> caption), which reports/report.py puts into REPORT.md. Titles drawn
in the figures carry no "Figure N", so they go into papers as they are.
"""

import json
import math
import os
import sys
import warnings

# Inset axes are placed explicitly; tight_layout's notice about them is expected.
warnings.filterwarnings("ignore", message=".*not compatible with tight_layout.*")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from mpl_toolkits.axes_grid1.inset_locator import inset_axes, mark_inset
except ImportError:  # pragma: no cover - message for the user
    sys.stderr.write(
        "plot.py: matplotlib is missing. Install Debian's package (sudo apt-get install python3-matplotlib,\n"
        "or `make deps`) and run it with /usr/bin/python3 (not a pyenv/virtualenv python3).\n"
    )
    sys.exit(3)

import plot_switching  # noqa: E402  (after the matplotlib check)
import plot_unequal  # noqa: E402
from _common import DataError, num, read_csv, read_json  # noqa: E402

SCENARIOS = ["corrected", "uncorrected", "over_both", "over_eps", "over_F", "under_both", "under_eps", "under_F"]
STATE_COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink"]


def have(d, *parts):
    return os.path.exists(os.path.join(d, *parts))


class Figures:
    def __init__(self, out_dir, formats=("png",)):
        self.out_dir = out_dir
        self.fig_dir = os.path.join(out_dir, "figures")
        if os.path.exists(self.fig_dir) and not os.path.isdir(self.fig_dir):
            raise DataError(f"{self.fig_dir}: is a file; the figures go into this folder (move the file)")
        os.makedirs(self.fig_dir, exist_ok=True)
        self.formats = formats
        self.captions = {}

    def save(self, fig, name, caption):
        """Writes name (a .png) at 200 dpi, and the same figure in every other requested format."""
        stem = os.path.splitext(name)[0]
        for fmt in self.formats:
            path = os.path.join(self.fig_dir, f"{stem}.{fmt}")
            fig.savefig(path, dpi=200)
            print(f"plot.py: wrote {path}")
        plt.close(fig)
        self.captions[f"{stem}.png"] = caption

    def write_index(self):
        with open(os.path.join(self.fig_dir, "figures.json"), "w") as f:
            json.dump(self.captions, f, indent=2)
            f.write("\n")


# ---------------------------------------------------------------- Figures 6, 7
def control_maps(F, d):
    if not have(d, "control_map.csv"):
        print("plot.py: no control_map/, skipping Figures 6-7")
        return
    rows = read_csv(os.path.join(d, "control_map.csv"))
    meta = read_json(os.path.join(d, "control_map.json"))
    strain = meta["inputs"]["strain"]
    curves = {}
    for r in rows:
        c = curves.setdefault((r["scheme"], r["scenario"]), ([], [], []))
        c[0].append(num(r["F_tot_N"]))
        c[1].append(num(r["output_force_N"]))
        c[2].append(int(r["n"]))
    info = {(c["scheme"], c["scenario"]): c for c in meta["curves"]}
    for fig_no, scheme in ((6, "batch"), (7, "orderly")):
        fig, axes = plt.subplots(2, 4, figsize=(17, 8), sharex=False)
        for ax, scenario in zip(axes.flat, SCENARIOS):
            if (scheme, scenario) not in curves:
                ax.set_visible(False)
                continue
            x, y, n = curves[(scheme, scenario)]
            ax.plot(x, x, color="0.75", lw=0.8, ls=":", label="output = control")
            ax.plot(x, y, color="k", lw=1.2, label="output force")
            transitions = info[(scheme, scenario)]["transitions"]
            for t in transitions:
                ax.axvline(t["control_signal_N"], color="tab:red", lw=0.7, ls="--")
                ax.plot([t["control_signal_N"]] * 2, [t["force_before_N"], t["force_after_N"]], "o", ms=3.5,
                        color="tab:red", mfc="white")
            kind = info[(scheme, scenario)]["discontinuity_type"]
            direction = info[(scheme, scenario)]["direction"]
            kind = "smooth" if kind == "none" else kind + ("" if direction == "none" else " " + direction)
            ax.set_title(f"{scenario}: {kind}", fontsize=10)
            ax.set_xlabel("control signal F_tot [N]")
            ax.set_ylabel("output force [N]")
            ax.grid(alpha=0.3)
            if transitions:
                t = transitions[0]
                c, fb, fa = t["control_signal_N"], t["force_before_N"], t["force_after_N"]
                half_w = 0.04 * x[-1] + t["dwell_width_N"]
                lo, hi = min(fb, fa), max(fb, fa)
                pad = max(0.03 * x[-1], 0.6 * (hi - lo))
                ins = inset_axes(ax, width="42%", height="38%", loc="lower right", borderpad=1.2)
                ins.plot(x, y, color="k", lw=1.0)
                ins.plot([c, c], [fb, fa], "o", ms=3, color="tab:red", mfc="white")
                ins.axvline(c, color="tab:red", lw=0.6, ls="--")
                ins.set_xlim(c - half_w, c + half_w)
                ins.set_ylim(lo - pad, hi + pad)
                ins.tick_params(labelsize=6)
                what = (f"dwell {t['dwell_width_N']:.1f} N" if t["dwell_width_N"] > 0 else f"jump {t['jump_N']:+.1f} N")
                ins.set_title(f"first transition {t['from']}->{t['to']}: {what}", fontsize=7)
                ins.set_xlabel("F_tot [N]", fontsize=6, labelpad=1)
                ins.set_ylabel("force [N]", fontsize=6, labelpad=1)
                mark_inset(ax, ins, loc1=2, loc2=4, fc="none", ec="0.6", lw=0.6)
        axes.flat[0].legend(loc="upper left", fontsize=8)
        fig.suptitle(f"{scheme.capitalize()} recruitment: output force vs control signal at strain {strain}"
                     " (red: recruitment transitions, open circles: one-sided limits)")
        fig.tight_layout()
        F.save(fig, f"fig{fig_no}_control_map_{scheme}.png",
               f"Figure {fig_no}: {scheme} recruitment, plant output force vs control signal F_tot at strain {strain} "
               f"for the eight controller models; red dashed lines mark recruitment transitions, open circles the "
               f"one-sided output-force limits; insets zoom on the first transition.")


# ---------------------------------------------------------------- Figures 8, 9
def force_strain(F, d):
    if not have(d, "force_strain_states.csv"):
        print("plot.py: no force_strain/, skipping Figures 8-9")
        return
    rows = read_csv(os.path.join(d, "force_strain_states.csv"))
    data = {}
    for r in rows:
        key = (r["scheme"], r["scenario"])
        st = data.setdefault(key, {})
        s = st.setdefault(int(r["state"]), ([], [], []))
        if r["produced"] == "1":
            s[0].append(num(r["strain"]))
            s[1].append(num(r["lowest_force_N"]))
            s[2].append(num(r["highest_force_N"]))
    bounds = {}
    for r in read_csv(os.path.join(d, "force_strain_boundaries.csv")):
        bounds.setdefault((r["scheme"], r["scenario"], int(r["from"])), []).append(
            (num(r["strain"]), num(r["gap_N"]), num(r["overlap_N"])))
    scenarios = ["corrected", "uncorrected", "over_both", "under_both"]
    for fig_no, scheme in ((8, "batch"), (9, "orderly")):
        fig, axes = plt.subplots(2, 2, figsize=(12, 9))
        for ax, scenario in zip(axes.flat, scenarios):
            states = data.get((scheme, scenario), {})
            for n in sorted(states):
                e, lo, hi = states[n]
                color = STATE_COLORS[(n - 1) % len(STATE_COLORS)]
                ax.fill_between(e, lo, hi, color=color, alpha=0.25, lw=0)
                ax.plot(e, lo, color=color, lw=0.8)
                ax.plot(e, hi, color=color, lw=0.8, label=f"n = {n}")
            # Gaps and overlaps as the engine classified them (force_strain_boundaries.csv, with its
            # tolerance), drawn from the top of state `from`: a gap up to the next state's lowest force.
            gap_label = overlap_label = True
            for n in sorted(states):
                hi_of = dict(zip(states[n][0], states[n][2]))
                b = bounds.get((scheme, scenario, n), [])
                xs = [x for x, _, _ in b if x in hi_of]
                gaps = {x: g for x, g, _ in b}
                overlaps = {x: o for x, _, o in b}
                if any(gaps[x] > 0 for x in xs):
                    ax.fill_between(xs, [hi_of[x] for x in xs], [hi_of[x] + gaps[x] for x in xs],
                                    where=[gaps[x] > 0 for x in xs], color="red", alpha=0.55, hatch="///", lw=0,
                                    label="gap (no state: chatter)" if gap_label else None)
                    gap_label = False
                if any(overlaps[x] > 0 for x in xs):
                    ax.fill_between(xs, [hi_of[x] - overlaps[x] for x in xs], [hi_of[x] for x in xs],
                                    where=[overlaps[x] > 0 for x in xs], color="black", alpha=0.35,
                                    hatch="\\\\\\", lw=0, label="overlap" if overlap_label else None)
                    overlap_label = False
            ax.set_title(scenario)
            ax.set_xlabel("strain eps [-]")
            ax.set_ylabel("output force [N]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="upper right")
        fig.suptitle(f"Force-strain space of {scheme} recruitment "
                     "(bands: forces each state n produces; red: gaps, grey: overlaps)")
        fig.tight_layout()
        F.save(fig, f"fig{fig_no}_force_strain_{scheme}.png",
               f"Figure {fig_no}: force-strain space of {scheme} recruitment for the corrected, uncorrected, "
               f"over_both and under_both controller models; colored bands are the output forces of each "
               f"recruitment state, red hatched areas gaps between states (jump up), grey hatched overlaps (jump down).")


# ---------------------------------------------------------------- Figure 10
def fig10(F, d):
    if not have(d, "summary.json"):
        print("plot.py: no fig10/, skipping Figure 10")
        return
    summary = read_json(os.path.join(d, "summary.json"))
    runs = {r["name"]: r for r in summary["runs"]}
    variants = [("csf", "c_SF = 1.1"), ("under_eps", "under_eps, no c_SF"), ("corrected", "corrected")]
    for scheme in ("batch", "orderly"):
        names = [(f"{scheme}_{v}", label) for v, label in variants if f"{scheme}_{v}" in runs]
        if not names:
            continue
        fig, axes = plt.subplots(2, len(names), figsize=(6 * len(names), 8), sharex=True, squeeze=False)
        for col, (name, label) in enumerate(names):
            rows = read_csv(os.path.join(d, runs[name]["csv"]))
            t = [num(r["t_s"]) for r in rows]
            th_des = [num(r["theta_des_deg"]) for r in rows]
            th = [num(r["theta_deg"]) for r in rows]
            ax = axes[0][col]
            ax.plot(t, th_des, color="0.5", ls="--", lw=1.0, label="theta_des")
            ax.plot(t, th, color="k", lw=1.0, label="theta")
            plus = [tr for tr in runs[name]["transitions"] if tr["bundle"] == "plus"]
            if len(plus) <= 20:
                for tr in plus:
                    ax.axvline(tr["t_s"], color="tab:red", lw=0.5, alpha=0.5)
            else:  # chatter: one rug mark per change instead of a forest of lines
                ax.plot([tr["t_s"] for tr in plus], [ax.get_ylim()[0]] * len(plus), "|", color="tab:red", ms=8,
                        label="+ bundle state changes")
            r = runs[name]
            ax.set_title(f"{name} ({label})\nefficiency {r['efficiency']:.3f}, IAE {r['IAE_rad_s']:.4f} rad s, "
                         f"switches + {r['switches']['plus']}, chatter {'yes' if r['chatter'] else 'no'}",
                         fontsize=9)
            ax.set_ylabel("arm angle theta [deg]")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper left", fontsize=8)
            # The second recruitment transition is the first change 2 -> 3 (in a chattering run the
            # second state change is usually a reversal 2 -> 1, which is not a recruitment transition).
            second = next((tr for tr in plus if tr.get("from") == 2 and tr.get("to") == 3), None)
            if second is not None:
                tc = second["t_s"]
                window = 0.6
                sel = [i for i, x in enumerate(t) if tc - window <= x <= tc + window]
                if sel:
                    ins = inset_axes(ax, width="40%", height="38%", loc="lower right", borderpad=1.5)
                    ins.plot([t[i] for i in sel], [th_des[i] for i in sel], color="0.5", ls="--", lw=0.9)
                    ins.plot([t[i] for i in sel], [th[i] for i in sel], color="k", lw=0.9)
                    for tr in plus:
                        if tc - window <= tr["t_s"] <= tc + window:
                            ins.axvline(tr["t_s"], color="tab:red", lw=0.5, alpha=0.6)
                    ins.set_xlim(tc - window, tc + window)
                    ins.tick_params(labelsize=6)
                    ins.set_title(f"second recruitment transition 2 -> 3 (t = {tc:.2f} s)", fontsize=7)
                    ins.set_xlabel("t [s]", fontsize=6, labelpad=1)
                    ins.set_ylabel("theta [deg]", fontsize=6, labelpad=1)
                    mark_inset(ax, ins, loc1=2, loc2=4, fc="none", ec="0.6", lw=0.6)
            ax = axes[1][col]
            units = sorted(k for k in rows[0] if k.startswith("P_plus_"))
            styles = [dict(lw=3.0, alpha=0.5), dict(lw=1.6, alpha=0.8), dict(lw=0.9, ls="--")]
            for i, k in enumerate(units):  # wide to narrow: MUs at the same pressure stay visible
                ax.plot(t, [num(r[k]) for r in rows], color=STATE_COLORS[i % len(STATE_COLORS)],
                        label=f"MU {i + 1}", **styles[min(i, len(styles) - 1)])
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("+ bundle MU pressure [kPa]")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper left", fontsize=8)
        fig.suptitle(f"Slow lift, {scheme} recruitment (red: + bundle recruitment changes)")
        fig.tight_layout()
        F.save(fig, f"fig10_{scheme}.png",
               f"Figure 10 ({scheme}): arm angle theta and theta_des vs time for the slow lift with c_SF = 1.1, "
               f"the under_eps controller without c_SF and the corrected controller; insets zoom on the second "
               f"+ bundle recruitment transition; bottom row: pressures of the + bundle MUs.")


# ---------------------------------------------------------------- sensitivity
def sensitivity(F, d):
    if not have(d, "sensitivity_grid.csv"):
        print("plot.py: no sensitivity/, skipping the sensitivity maps")
        return
    rows = read_csv(os.path.join(d, "sensitivity_grid.csv"))
    point = read_json(os.path.join(d, "sensitivity_point.json"))
    p = [num(r["pressure_Pa"]) / 1e3 for r in rows]
    e = [num(r["strain"]) for r in rows]
    fields = [("dF_dF_fit_N_per_N_analytic", "dF/dF_fit (E37) [N/N]"),
              ("dF_deps_fit_N_analytic", "dF/deps_fit (E38) [N]"),
              ("ratio_eps_to_F_10pct", "0.1 eps_fit dF/deps_fit / (0.1 F_fit dF/dF_fit) [-]")]
    fig, axes = plt.subplots(1, 3, figsize=(17, 5))
    for ax, (field, label) in zip(axes, fields):
        v = [num(r[field]) for r in rows]
        if field == "ratio_eps_to_F_10pct":
            # 0 at eps = 0 (dF/deps_fit = 0), unbounded next to buckling: log colors, clipped at 1e-2 .. 1e2.
            keep = [i for i, x in enumerate(v) if x > 0]
            sc = ax.scatter([p[i] for i in keep], [e[i] for i in keep], c=[v[i] for i in keep], s=28, marker="s",
                            cmap="coolwarm", norm=LogNorm(vmin=1e-2, vmax=1e2))
            ax.scatter([p[i] for i, x in enumerate(v) if not x > 0], [e[i] for i, x in enumerate(v) if not x > 0],
                       c="0.8", s=28, marker="s")
            fig.colorbar(sc, ax=ax, label=label + " (log)", extend="both")
        else:
            sc = ax.scatter(p, e, c=v, s=28, marker="s", cmap="viridis")
            fig.colorbar(sc, ax=ax, label=label)
        ax.plot([point["pressure_Pa"] / 1e3], [point["strain"]], "r*", ms=12,
                label=f"300 kPa, eps 0.15: ratio {point['ratio_eps_to_F_10pct']:.2f}")
        ax.set_xlabel("pressure P [kPa]")
        ax.set_ylabel("strain eps [-]")
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=8, loc="upper left")
    fig.suptitle("Sensitivity of the force model to the fits (docs/model.md section 8), unbuckled points")
    fig.tight_layout()
    F.save(fig, "sensitivity_maps.png",
           "Sensitivity maps over pressure and strain (unbuckled points): dF/dF_fit (E37), dF/deps_fit (E38) and "
           "the ratio of the force changes for a 10 % error in eps_fit and in F_fit (log colors; red: the free-strain "
           "fit matters more); grey: eps = 0, where the ratio is 0; the star marks 300 kPa, eps 0.15.")


# ---------------------------------------------------------------- fit
def fit(F, d):
    stems = sorted(f[: -len(".curves.csv")] for f in os.listdir(d) if f.endswith(".curves.csv"))
    if not stems:
        print("plot.py: no fit/, skipping the fit")
        return
    curves = read_csv(os.path.join(d, stems[0] + ".curves.csv"))
    residuals = read_csv(os.path.join(d, stems[0] + ".residuals.csv"))
    p = [num(r["pressure_kPa"]) for r in curves]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, (name, col, label) in zip(axes, [("blocked_force", "blocked_force", "blocked force F_fit [N]"),
                                             ("free_strain", "free_strain", "free strain eps_fit [-]")]):
        suffix = "_N" if name == "blocked_force" else ""
        val = [num(r[col + suffix]) for r in curves]
        lo = [num(r[col + "_lo" + suffix]) for r in curves]
        hi = [num(r[col + "_hi" + suffix]) for r in curves]
        ax.fill_between(p, lo, hi, color="tab:blue", alpha=0.3, label="95 % confidence band")
        ax.plot(p, val, color="tab:blue", lw=1.2, label="fit")
        pts = [r for r in residuals if r["curve"] == name]
        ax.plot([num(r["pressure_kPa"]) for r in pts], [num(r["measured"]) for r in pts], "k.", ms=4,
                label="synthetic data")
        ax.set_xlabel("pressure P [kPa]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        if pts:
            ins = inset_axes(ax, width="35%", height="30%", loc="lower right", borderpad=1.5)
            ins.plot([num(r["pressure_kPa"]) for r in pts], [num(r["residual"]) for r in pts], "k.", ms=3)
            ins.axhline(0, color="0.5", lw=0.6)
            ins.set_xlabel("P [kPa]", fontsize=6, labelpad=1)
            ins.set_ylabel("residual" + (" [N]" if suffix else " [-]"), fontsize=6, labelpad=1)
            ins.tick_params(labelsize=6)
    fig.suptitle("Fit of blocked force and free strain to the characterization data")
    fig.tight_layout()
    F.save(fig, "fit.png",
           "Fit of blocked force and free strain to the synthetic characterization data, with the 95 % confidence "
           "band of each fitted curve (band drawn as a shaded area) and the residuals in the insets.")


# ---------------------------------------------------------------- Figure 11
def fig11(F, d):
    if not have(d, "results.csv"):
        print("plot.py: no fig11/, skipping Figure 11")
        return
    rows = read_csv(os.path.join(d, "results.csv"))
    schemes = ["batch", "orderly", "semu"]
    d_key, r_key = "trajectory.duration_s", "trajectory.range_deg"
    durations = sorted({num(r[d_key]) for r in rows})
    ranges = sorted({num(r[r_key]) for r in rows})
    grid = {(r["scheme"], num(r[d_key]), num(r[r_key])): r for r in rows}
    fig, axes = plt.subplots(2, 3, figsize=(17, 9))
    for row, (metric, label, log) in enumerate([("efficiency", "efficiency eta [-]", False),
                                                ("IAE_rad_s", "IAE [rad s]", True)]):
        values = [num(r[metric]) for r in rows if not math.isnan(num(r[metric]))]
        vmin, vmax = min(values), max(values)
        for col, scheme in enumerate(schemes):
            ax = axes[row][col]
            z = [[num(grid[(scheme, d, a)][metric]) if (scheme, d, a) in grid else math.nan for d in durations]
                 for a in ranges]
            norm = LogNorm(vmin=max(vmin, 1e-12), vmax=vmax) if log and vmin > 0 else None
            mesh = ax.pcolormesh(durations, ranges, z, shading="nearest", cmap="viridis",
                                 norm=norm, vmin=None if norm else vmin, vmax=None if norm else vmax)
            fig.colorbar(mesh, ax=ax, label=label)
            chat = [(d, a) for (s, d, a), r in grid.items() if s == scheme and r.get("chatter") in ("1", "true")]
            if chat:
                ax.plot([c[0] for c in chat], [c[1] for c in chat], "rx", ms=5, label="chatter")
                ax.legend(fontsize=8, loc="upper right")
            ax.set_xscale("log")
            ax.set_xlabel("lift duration [s]")
            ax.set_ylabel("lift range dtheta [deg]")
            ax.set_title(f"{scheme}: {label}")
    fig.suptitle("Efficiency and tracking error of lifts over duration and range (c_SF = 1.1)")
    fig.tight_layout()
    F.save(fig, "fig11_surfaces.png",
           "Figure 11: heat maps of efficiency (top) and IAE (bottom, log color scale) over lift duration and "
           "range for batch, orderly and SEMU; red crosses mark runs flagged as chattering.")


# ---------------------------------------------------------------- c_SF design curve
def csf_curve(F, d):
    if not have(d, "csf_curve.csv"):
        print("plot.py: no csf_design/, skipping the c_SF design curve")
        return
    rows = read_csv(os.path.join(d, "csf_curve.csv"))
    meta = read_json(os.path.join(d, "csf_curve.json"))
    found = [r for r in rows if r["chatter_free_in_range"] == "1"]
    missing = [r for r in rows if r["chatter_free_in_range"] != "1"]
    s_eps = [num(r["s_eps"]) for r in found]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    ax = axes[0]
    ax.plot(s_eps, [num(r["required_c_SF"]) for r in found], "o-", color="tab:blue",
            label="smallest chatter-free c_SF (famvr tune-csf)")
    grid = [min(s_eps) + (max(s_eps) - min(s_eps)) * k / 50 for k in range(51)] if s_eps else []
    ax.plot(grid, [1 / x for x in grid], color="0.5", ls="--", lw=1,
            label="c_SF = 1 / s_eps (controller free strain = true)")
    if missing:
        ax.plot([num(r["s_eps"]) for r in missing], [meta["c_SF_upper"]] * len(missing), "rx", ms=8,
                label=f"chatters even at c_SF = {meta['c_SF_upper']}")
    ax.set_xlabel("controller free-strain scale s_eps [-]")
    ax.set_ylabel("required c_SF [-]")
    ax.set_title(f"c_SF design curve ({meta['trajectories']} lifts per point, tolerance {meta['tolerance']})",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax = axes[1]
    ax.plot(s_eps, [num(r["mean_efficiency"]) for r in found], "o-", color="tab:green")
    ax.set_xlabel("controller free-strain scale s_eps [-]")
    ax.set_ylabel("mean efficiency at the required c_SF [-]", color="tab:green")
    ax2 = ax.twinx()
    ax2.plot(s_eps, [num(r["mean_IAE_rad_s"]) for r in found], "s--", color="tab:purple")
    ax2.set_ylabel("mean IAE at the required c_SF [rad s]", color="tab:purple")
    ax.set_title("cost of the safety factor: efficiency and tracking error", fontsize=10)
    ax.grid(alpha=0.3)
    fig.suptitle("c_SF design curve: how much safety factor an under-estimated free-strain fit needs")
    fig.tight_layout()
    F.save(fig, "csf_design.png",
           "c_SF design curve: the smallest c_SF for which no lift of the set chatters, versus the controller's "
           "free-strain scale s_eps (dashed: c_SF = 1 / s_eps), and the set's mean efficiency and IAE there.")


# ---------------------------------------------------------------- any simulate run
def simulate_runs(F, d):
    summary = read_json(os.path.join(d, "summary.json"))
    runs = summary["runs"]
    names = {r["name"] for r in runs}
    if any(n.endswith(("_csf", "_under_eps", "_corrected")) for n in names):
        fig10(F, d)  # the Figure 10 layout (studies-data/fig10.json)
        return
    for first in range(0, len(runs), 4):
        group = runs[first:first + 4]
        fig, axes = plt.subplots(2, len(group), figsize=(6 * len(group), 7), sharex="col", squeeze=False)
        for col, r in enumerate(group):
            rows = read_csv(os.path.join(d, r["csv"]))
            t = [num(x["t_s"]) for x in rows]
            ax = axes[0][col]
            ax.plot(t, [num(x["theta_des_deg"]) for x in rows], color="0.5", ls="--", lw=1, label="theta_des")
            ax.plot(t, [num(x["theta_deg"]) for x in rows], color="k", lw=1, label="theta")
            for tr in r["transitions"][:200]:
                if tr["bundle"] == "plus":
                    ax.axvline(tr["t_s"], color="tab:red", lw=0.4, alpha=0.4)
            eff = "n/a" if r["efficiency"] is None else f"{r['efficiency']:.3f}"
            ax.set_title(f"{r['name']} ({r['scheme']}): efficiency {eff}, IAE {r['IAE_rad_s']:.4g} rad s,\n"
                         f"switches + {r['switches']['plus']}, chatter {'yes' if r['chatter'] else 'no'}", fontsize=9)
            ax.set_ylabel("arm angle [deg]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="best")
            ax = axes[1][col]
            for i, k in enumerate(sorted(k for k in rows[0] if k.startswith("P_plus_"))):
                ax.plot(t, [num(x[k]) for x in rows], color=STATE_COLORS[i % len(STATE_COLORS)], lw=1.2,
                        label=f"MU {i + 1}")
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("+ bundle MU pressure [kPa]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="best")
        fig.suptitle("Closed-loop lifts (red: + bundle recruitment changes)")
        fig.tight_layout()
        F.save(fig, f"simulate_{first // 4 + 1}.png",
               "Arm angle and theta_des (top) and + bundle MU pressures (bottom) of each run of the simulation; "
               "red lines mark the + bundle's recruitment changes.")


# ---------------------------------------------------------------- any sweep table
SWEEP_METRICS = [("efficiency", "efficiency eta [-]", False), ("IAE_rad_s", "IAE [rad s]", True)]


def sweep_table(F, d):
    meta = read_json(os.path.join(d, "results.json"))
    rows = read_csv(os.path.join(d, "results.csv"))
    fields = meta["space"]["fields"]
    numeric = [f for f in fields if all(_is_number(r[f]) for r in rows)]
    categorical = [f for f in fields if f not in numeric]
    if fields == ["trajectory.duration_s", "trajectory.range_deg", "scheme"] and meta["space"]["kind"] == "grid":
        fig11(F, d)  # the Figure 11 layout
        return
    groups = sorted({tuple(r[c] for c in categorical) for r in rows})
    label = lambda g: ", ".join(f"{c.split('.')[-1]}={v}" for c, v in zip(categorical, g)) or "all points"
    if len(numeric) == 2 and meta["space"]["kind"] == "grid":
        xk, yk = numeric
        xs = sorted({num(r[xk]) for r in rows})
        ys = sorted({num(r[yk]) for r in rows})
        fig, axes = plt.subplots(2, len(groups), figsize=(5.5 * len(groups), 8.5), squeeze=False)
        for row, (metric, mlabel, log) in enumerate(SWEEP_METRICS):
            values = [num(r[metric]) for r in rows if not math.isnan(num(r[metric]))]
            for col, g in enumerate(groups):
                ax = axes[row][col]
                cell = {(num(r[xk]), num(r[yk])): num(r[metric]) for r in rows
                        if tuple(r[c] for c in categorical) == g}
                z = [[cell.get((x, y), math.nan) for x in xs] for y in ys]
                norm = LogNorm(vmin=max(min(values), 1e-12), vmax=max(values)) if log and values and min(values) > 0 \
                    else None
                mesh = ax.pcolormesh(xs, ys, z, shading="nearest", cmap="viridis", norm=norm)
                fig.colorbar(mesh, ax=ax, label=mlabel)
                if _log_spaced(xs):
                    ax.set_xscale("log")
                ax.set_xlabel(xk)
                ax.set_ylabel(yk)
                ax.set_title(f"{label(g)}: {mlabel}", fontsize=9)
        fig.suptitle(f"Sweep over {xk} x {yk}")
        caption = f"Heat maps of efficiency (top) and IAE (bottom) over {xk} x {yk}, one column per {label(())}."
    else:
        xs_fields = numeric or fields[:1]
        fig, axes = plt.subplots(2, len(xs_fields), figsize=(6 * len(xs_fields), 8), squeeze=False)
        for col, xk in enumerate(xs_fields):
            for row, (metric, mlabel, log) in enumerate(SWEEP_METRICS):
                ax = axes[row][col]
                for i, g in enumerate(groups):
                    sel = sorted(((num(r[xk]) if xk in numeric else r[xk], num(r[metric])) for r in rows
                                  if tuple(r[c] for c in categorical) == g), key=lambda p: p[0])
                    style = "o-" if len(numeric) == 1 else "o"
                    ax.plot([p[0] for p in sel], [p[1] for p in sel], style, ms=3, lw=1,
                            color=STATE_COLORS[i % len(STATE_COLORS)], label=label(g))
                if xk in numeric and _log_spaced(sorted({num(r[xk]) for r in rows})):
                    ax.set_xscale("log")
                if log:
                    ax.set_yscale("log")
                ax.set_xlabel(xk)
                ax.set_ylabel(mlabel)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=8)
        fig.suptitle("Sweep: efficiency and IAE against " + ", ".join(xs_fields))
        caption = "Efficiency (top) and IAE (bottom) of every point of the sweep against " + ", ".join(xs_fields) + "."
    fig.tight_layout()
    F.save(fig, "sweep.png", caption)


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _log_spaced(values):
    v = [x for x in values if x > 0]
    return len(v) >= 3 and len(v) == len(values) and v[-1] / v[0] > 50


# ---------------------------------------------------------------- tune history
def tune_history(F, d):
    meta = read_json(os.path.join(d, "tune.json"))
    rows = read_csv(os.path.join(d, "history.csv"))
    names = [v["name"] for v in meta["variables"]]
    fig, axes = plt.subplots(1 + len(names), 1, figsize=(9, 2.4 * (1 + len(names))), sharex=True, squeeze=False)
    k = [int(r["evaluation"]) for r in rows]
    obj = [num(r["objective"]) for r in rows]
    best = []
    for x in obj:
        best.append(x if not best or x < best[-1] else best[-1])
    ax = axes[0][0]
    ax.plot(k, obj, ".", ms=3, color="0.5", label="objective J")
    ax.plot(k, best, "-", color="tab:blue", label="best so far")
    ax.set_ylabel("objective J [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{meta['algorithm']}: J {meta['start']['objective']:.4g} -> {meta['best']['objective']:.4g} "
                 f"in {meta['evaluations']} evaluations ({meta['stop_reason']})", fontsize=9)
    bounds = {v["name"]: v for v in meta["variables"]}
    for i, n in enumerate(names):
        ax = axes[i + 1][0]
        ax.plot(k, [num(r[n]) for r in rows], ".", ms=3, color=STATE_COLORS[i % len(STATE_COLORS)])
        for b in ("lower", "upper"):
            ax.axhline(bounds[n][b], color="0.6", ls=":", lw=1)
        ax.axhline(meta["best"]["point"][n], color="k", lw=0.8, label=f"best {meta['best']['point'][n]:.4g}")
        ax.set_ylabel(n)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1][0].set_xlabel("evaluation")
    fig.suptitle("Tuning history")
    fig.tight_layout()
    F.save(fig, "tune_history.png",
           "Objective of every evaluation and the best so far (top); each tuned variable per evaluation, its "
           "bounds (dotted) and the best point (solid).")


# ---------------------------------------------------------------- kinds of folders
# (name, detect(dir) -> bool, draw(F, dir)). A new kind of folder is one detector and one function.
KINDS = [
    ("reproduce", lambda d: have(d, "manifest.json"), None),  # every part below, in its subfolder
    ("simulate", lambda d: have(d, "summary.json"), simulate_runs),
    ("sweep", lambda d: have(d, "results.json") and have(d, "results.csv"), sweep_table),
    ("tune", lambda d: have(d, "tune.json") and have(d, "history.csv"), tune_history),
    ("tune-csf", lambda d: have(d, "csf_curve.json"), csf_curve),
    ("control-map", lambda d: have(d, "control_map.json"), control_maps),
    ("force-strain", lambda d: have(d, "force_strain.json"), force_strain),
    ("sensitivity", lambda d: have(d, "sensitivity_grid.csv"), sensitivity),
    ("fit", lambda d: any(f.endswith(".curves.csv") for f in os.listdir(d)), fit),
    # famvr anti-chatter (reports/plot_switching.py, issue 18)
    ("anti-chatter", lambda d: have(d, "anti_chatter.csv"),
     lambda F, d: F.captions.update(plot_switching.plot(os.path.dirname(os.path.normpath(d)), F.fig_dir))),
    # bundles of unequal MUs (reports/plot_unequal.py, issue 20): a folder of variant folders
    ("unequal-units", lambda d: bool(plot_unequal.report_unequal.variants(d)),
     lambda F, d: F.captions.update(plot_unequal.plot(d, F.fig_dir))),
]


def register(name, detect, draw):
    """For reports/plot_gsa.py, plot_uq.py, ...: a new kind of folder. It goes before the generic sweep
    table: a folder is drawn as its first kind that fits, and a famvr gsa folder also holds results.csv."""
    KINDS.insert(next(i for i, k in enumerate(KINDS) if k[0] == "sweep"), (name, detect, draw))


def load_extensions():
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    for module in ("plot_gsa", "plot_uq", "air_comparison", "plot_identify", "plot_resistive"):
        if os.path.exists(os.path.join(here, module + ".py")):
            __import__(module).register(register)


def kinds_of(d):
    return [(name, draw) for name, detect, draw in KINDS if detect(d)]


def draw_folder(F, d, depth=0):
    found = kinds_of(d)
    drawn = 0
    for name, draw in found:
        if draw is None:  # a reproduce folder: its parts are subfolders
            for sub in sorted(os.listdir(d)):
                if os.path.isdir(os.path.join(d, sub)) and sub != "figures" and depth < 2:
                    drawn += draw_folder(F, os.path.join(d, sub), depth + 1)
            continue
        print(f"plot.py: {d}: {name}")
        draw(F, d)
        drawn += 1
        break  # one kind per folder (the first that fits)
    return drawn


def main(argv):
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir", nargs="?", default="reports/out", help="a famvr output folder")
    parser.add_argument("--format", default="", help="extra formats besides PNG, e.g. pdf,svg")
    args = parser.parse_args(argv[1:])
    formats = ["png"] + [f for f in args.format.replace(" ", "").split(",") if f and f != "png"]
    for f in formats:
        if f not in ("png", "pdf", "svg"):
            sys.stderr.write(f"famvr: error: plot: unknown format {f!r} (png, pdf, svg)\n")
            return 2
    if not os.path.isdir(args.dir):
        sys.stderr.write(f"famvr: error: plot: {args.dir} is not a folder\n")
        return 2
    load_extensions()
    # A folder that famvr did not write as it is (a corrupt summary.json, a truncated CSV, a
    # `figures` that is a file, a file without the columns famvr writes) is the user's error:
    # one line naming it and exit 2, never a traceback.
    try:
        F = Figures(args.dir, formats)
        if draw_folder(F, args.dir) == 0:
            sys.stderr.write(f"famvr: error: plot: {args.dir} holds no famvr output that plot.py knows "
                             f"(kinds: {', '.join(k[0] for k in KINDS)})\n")
            return 2
        F.write_index()
    except DataError as e:
        sys.stderr.write(f"famvr: error: plot: {e}\n")
        return 2
    except OSError as e:
        sys.stderr.write(f"famvr: error: plot: {e.filename or args.dir}: {e.strerror or e}\n")
        return 2
    except (KeyError, IndexError, ValueError, TypeError) as e:
        sys.stderr.write(f"famvr: error: plot: {args.dir}: a file does not hold what famvr writes "
                         f"({type(e).__name__}: {e}); rewrite the folder with famvr\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
