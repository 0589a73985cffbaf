"""Incompressible fluid vs compressible air with ISO 6358 valves (issue 19; docs/model.md section 13,
X5-X10): does the recruitment scheme matter once the fluid and the valves are real?

Reads two famvr sweep folders of the same grid (Figure 11's: lift duration x range x scheme), the
study's incompressible fluid (OUT/fig11) and air (OUT/fig11_air), and
  - compare(out_dir) -> a dict of the batch-orderly differences per fluid (used by both below);
  - plot(out_dir, fig_dir) draws air_vs_incompressible.png, returns {png: caption};
  - section(out_dir, figures) returns REPORT.md lines.
Reads famvr's files only; computes no physics (means and differences of the tables' columns).
"""

import math
import os

from _common import fmt, num, read_csv

FLUIDS = (("fig11", "incompressible, ideal valves"), ("fig11_air", "air, ISO 6358 valves"))
SCHEMES = ("batch", "orderly", "semu")


def available(out_dir):
    return all(os.path.exists(os.path.join(out_dir, name, "results.csv")) for name, _ in FLUIDS)


def _table(path):
    """{(duration_s, range_deg): {scheme: row}} of a Figure 11 sweep's results.csv."""
    table = {}
    for r in read_csv(path):
        key = (num(r["trajectory.duration_s"]), num(r["trajectory.range_deg"]))
        table.setdefault(key, {})[r["scheme"]] = r
    return table


def _mean(values):
    values = [v for v in values if math.isfinite(v)]
    return sum(values) / len(values) if values else math.nan


def compare(out_dir):
    """Per fluid: the grid, orderly - batch of efficiency and of IAE (relative to batch) per point,
    and the means per scheme of efficiency, IAE, E_in and the air drawn."""
    result = {}
    for name, label in FLUIDS:
        table = _table(os.path.join(out_dir, name, "results.csv"))
        keys = sorted(k for k, v in table.items() if all(s in v for s in SCHEMES))
        d_eff, d_iae = {}, {}
        for k in keys:
            b, o = table[k]["batch"], table[k]["orderly"]
            d_eff[k] = num(o["efficiency"]) - num(b["efficiency"])
            iae_b = num(b["IAE_rad_s"])
            d_iae[k] = (num(o["IAE_rad_s"]) - iae_b) / iae_b if iae_b > 0 else math.nan
        means = {}
        for s in SCHEMES:
            rows = [table[k][s] for k in keys]
            means[s] = {col: _mean([num(r.get(col)) for r in rows])
                        for col in ("efficiency", "IAE_rad_s", "E_in_J", "air_mass_drawn_kg", "max_units_plus",
                                    "pressure_error_rms_kPa")}
        result[name] = {"label": label, "keys": keys, "d_eff": d_eff, "d_iae": d_iae, "means": means,
                        "points": len(keys)}
    return result


def plot(out_dir, fig_dir):
    if not available(out_dir):
        return {}
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = compare(out_dir)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    for col, (name, label) in enumerate(FLUIDS):
        keys = c[name]["keys"]
        durations = sorted({k[0] for k in keys})
        ranges = sorted({k[1] for k in keys})
        for row, (metric, title, unit) in enumerate(
                (("d_eff", "efficiency: orderly - batch", "[-]"),
                 ("d_iae", "IAE: (orderly - batch) / batch", "[-]"))):
            grid = [[c[name][metric].get((d, r), math.nan) for d in durations] for r in ranges]
            finite = [abs(v) for line in grid for v in line if math.isfinite(v)]
            span = max(finite) if finite else 1.0
            ax = axes[row][col]
            mesh = ax.pcolormesh(durations, ranges, grid, shading="nearest", cmap="RdBu_r", vmin=-span, vmax=span)
            ax.set_xscale("log")
            ax.set_xlabel("lift duration [s]")
            ax.set_ylabel("lift range [deg]")
            ax.set_title(f"{label}\n{title}", fontsize=10)
            fig.colorbar(mesh, ax=ax, label=unit)
    fig.suptitle("Batch vs orderly recruitment with the study's fluid and with air (Figure 11 grid)")
    fig.tight_layout()
    name = "air_vs_incompressible.png"
    fig.savefig(os.path.join(fig_dir, name), dpi=200)
    plt.close(fig)
    print(f"air_comparison.py: wrote {os.path.join(fig_dir, name)}")
    return {name: "Orderly minus batch recruitment over Figure 11's grid (lift duration x range), efficiency "
                  "(top) and relative IAE (bottom), with the study's incompressible fluid and ideal valves (left) "
                  "and with compressible air through ISO 6358 valves (right, docs/model.md section 13). Red: "
                  "orderly higher; the colour scales differ by about three orders of magnitude."}


def register(reg):
    """reports/plot.py's hook: a famvr reproduce folder holding fig11/ and fig11_air/."""
    reg("air-vs-incompressible", available, lambda F, d: F.captions.update(plot(d, F.fig_dir)))


def section(out_dir, figures):
    if not available(out_dir):
        return []
    c = compare(out_dir)
    inc, air = c["fig11"], c["fig11_air"]
    lines = ["## Compressible air and valves: does the recruitment scheme matter?", ""]
    lines.append(
        "The reference study closes by suggesting that a compressible working fluid, valve dynamics and flow "
        "limits may separate batch and orderly recruitment, which with its incompressible fluid perform almost "
        "the same. famvr adds those models (docs/model.md section 13): air as an ideal gas at the ambient "
        "temperature, fluid energy as the exergy of the supply air drawn (X5-X7), and an ISO 6358 valve on each "
        "MU (X9, X10) whose pressure becomes a state integrated together with the arm. "
        "`studies-data/fig11_air.json` is Figure 11's grid with air and a valve of C = 4e-9 m^3/(s Pa), b_c = 0.3, "
        "roughly a small fast-switching solenoid valve (see the study's description for the source).")
    lines.append("")
    lines.append("| fluid | scheme | mean efficiency | mean IAE [rad s] | mean E_in [J] | mean air drawn [g] |")
    lines.append("|---|---|---|---|---|---|")
    for fl in (inc, air):
        for s in SCHEMES:
            m = fl["means"][s]
            lines.append(f"| {fl['label']} | {s} | {fmt(m['efficiency'], 4)} | {fmt(m['IAE_rad_s'], 4)} | "
                         f"{fmt(m['E_in_J'], 4)} | {fmt(m['air_mass_drawn_kg'] * 1e3, 4)} |")
    lines.append("")

    def spread(fl, metric):
        values = [v for v in fl[metric].values() if math.isfinite(v)]
        return (_mean(values), max(values, key=abs) if values else math.nan)

    ie, ii = spread(inc, "d_eff"), spread(inc, "d_iae")
    ae, ai = spread(air, "d_eff"), spread(air, "d_iae")
    lines.append(
        f"Orderly minus batch over the {inc['points']} grid points: with the study's fluid the efficiency differs "
        f"by {fmt(ie[0], 3)} on average (largest {fmt(ie[1], 3)}) and the IAE by {fmt(100 * ii[0], 3)} % "
        f"(largest {fmt(100 * ii[1], 3)} %); with air and ISO 6358 valves by {fmt(ae[0], 3)} (largest {fmt(ae[1], 3)}) "
        f"and {fmt(100 * ai[0], 3)} % (largest {fmt(100 * ai[1], 3)} %).")
    lines.append("")
    lines.append(
        "Most of the grid's lifts need one MU, and there batch and orderly are the same controller; the schemes "
        "differ only on the lifts that recruit more (largest state of the + bundle above 1 under batch). On those:")
    lines.append("")
    lines.append("| fluid | lifts | scheme | mean efficiency | mean IAE [rad s] | mean E_in [J] | air drawn [g] | "
                 "air vented [g] | RMS pressure error [kPa] |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    multi = {}
    for name, _ in FLUIDS:
        fl = c[name]
        table = _table(os.path.join(out_dir, name, "results.csv"))
        keys = [k for k in fl["keys"] if num(table[k]["batch"]["max_units_plus"]) > 1]
        multi[name] = {}
        for s in ("batch", "orderly"):
            m = {col: _mean([num(table[k][s].get(col)) for k in keys])
                 for col in ("efficiency", "IAE_rad_s", "E_in_J", "air_mass_drawn_kg", "air_mass_vented_kg",
                             "pressure_error_rms_kPa")}
            multi[name][s] = m
            lines.append(f"| {fl['label']} | {len(keys)} | {s} | {fmt(m['efficiency'], 4)} | {fmt(m['IAE_rad_s'], 4)} | "
                         f"{fmt(m['E_in_J'], 4)} | {fmt(m['air_mass_drawn_kg'] * 1e3, 3)} | "
                         f"{fmt(m['air_mass_vented_kg'] * 1e3, 3)} | {fmt(m['pressure_error_rms_kPa'], 3)} |")
    lines.append("")
    b, o = multi["fig11_air"]["batch"], multi["fig11_air"]["orderly"]
    bi, oi = multi["fig11"]["batch"], multi["fig11"]["orderly"]

    def rel(x, y):
        return 100.0 * (x - y) / y if math.isfinite(x) and math.isfinite(y) and y != 0 else math.nan

    winner = "orderly" if o["E_in_J"] < b["E_in_J"] else "batch"
    lines.append(
        f"So the answer is yes: with the study's fluid the two schemes stay within {fmt(abs(rel(bi['E_in_J'], oi['E_in_J'])), 2)} % "
        f"in E_in on these lifts, while with air batch draws {fmt(rel(b['E_in_J'], o['E_in_J']), 3)} % more exergy "
        f"than orderly ({fmt(b['E_in_J'], 4)} vs {fmt(o['E_in_J'], 4)} J), its efficiency is "
        f"{fmt(-rel(b['efficiency'], o['efficiency']), 3)} % lower and its IAE {fmt(rel(b['IAE_rad_s'], o['IAE_rad_s']), 3)} % "
        f"higher; {winner} wins. Where it comes from: at each transition batch recruitment drops every active MU to "
        "the new, lower common pressure and fills the new MU, while orderly keeps the full MUs at P_sys and fills "
        "one. With an incompressible fluid an MU's volume is set by its strain, not its pressure, so the supply "
        "(E6: P_sys per volume that enters) pays the same for both; with air the mass in an MU grows with its "
        "pressure (X5), so every gram vented to re-pressurise was drawn at the supply's exergy (X6): batch vents "
        f"{fmt(b['air_mass_vented_kg'] * 1e3, 3)} g per lift against orderly's {fmt(o['air_mass_vented_kg'] * 1e3, 3)} g, "
        "and its MUs lag their commands more through the finite valves (RMS pressure error "
        f"{fmt(b['pressure_error_rms_kPa'], 3)} vs {fmt(o['pressure_error_rms_kPa'], 3)} kPa).")
    lines.append("")
    if "air_vs_incompressible.png" in figures:
        lines.append("![air_vs_incompressible.png](figures/air_vs_incompressible.png)")
        lines.append("")
    return lines
