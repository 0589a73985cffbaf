#!/usr/bin/env python3
"""REPORT.md from the output of `famvr reproduce --out DIR` (default reports/out).

Standard library only (works with any python3): reads manifest.json and the parts' JSON / CSV,
and DIR/figures/figures.json written by reports/plot.py when matplotlib is available. Every number
in the report is read from famvr's output; nothing of the physics is recomputed here.
"""

import math
import os
import sys

import air_comparison  # reports/air_comparison.py (issue 19)
import report_resistive  # reports/report_resistive.py (issue 30)
import report_switching
import report_unequal
from _common import fmt, markdown_table, num, read_csv, read_json


class Report:
    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.lines = []
        fig_index = os.path.join(out_dir, "figures", "figures.json")
        self.figures = read_json(fig_index) if os.path.exists(fig_index) else {}

    def p(self, *parts):
        return os.path.join(self.out_dir, *parts)

    def have(self, *parts):
        return os.path.exists(self.p(*parts))

    def add(self, text=""):
        self.lines.append(text)

    def figure(self, name):
        if name in self.figures:
            self.add(f"![{name}](figures/{name})")
            self.add("")
            self.add(f"*{self.figures[name]}*")
            self.add("")
        elif not self.figures:
            self.add(f"(figure `figures/{name}` not drawn: matplotlib missing, see the top of this report)")
            self.add("")

    def table(self, header, rows):
        self.lines += markdown_table(header, rows)


def efficiency_gain(rows):
    """Per (duration, range) point, eta(scheme) / eta(semu); returns {scheme: (median, min, max, count)}."""
    eta = {}
    for r in rows:
        try:
            v = float(r["efficiency"])
        except (KeyError, ValueError):
            continue
        eta[(r["scheme"], r["trajectory.duration_s"], r["trajectory.range_deg"])] = v
    out = {}
    for scheme in ("batch", "orderly"):
        ratios = []
        for (s, d, a), v in eta.items():
            base = eta.get(("semu", d, a))
            if s == scheme and base and base > 0 and not math.isnan(v) and not math.isnan(base):
                ratios.append(v / base)
        if ratios:
            ratios.sort()
            mid = len(ratios) // 2
            median = ratios[mid] if len(ratios) % 2 else 0.5 * (ratios[mid - 1] + ratios[mid])
            out[scheme] = (median, ratios[0], ratios[-1], len(ratios))
    return out


def median(values):
    v = sorted(values)
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else 0.5 * (v[mid - 1] + v[mid])


def misleading_numbers(R):
    """Where a number of this report could mislead, measured on the files (REPORT.md section)."""
    notes = []
    if R.have("fig11", "results.csv"):
        rows = read_csv(R.p("fig11", "results.csv"))
        key = lambda r: (r["trajectory.duration_s"], r["trajectory.range_deg"])
        by = {(r["scheme"], key(r)): r for r in rows}
        eta = lambda r: num(r["efficiency"])
        pairs = [(eta(by[("batch", k)]), eta(by[("orderly", k)])) for (s, k) in by if s == "batch"
                 and ("orderly", k) in by]
        rel = [abs(b - o) / o for b, o in pairs if o > 0 and not math.isnan(b) and not math.isnan(o)]
        batch = [r for r in rows if r["scheme"] == "batch"]
        one_mu = [r for r in batch if r.get("max_units_plus") == "1"]
        gains_one, gains_more = [], []
        for r in batch:
            base = by.get(("semu", key(r)))
            if base is None or not eta(base) > 0 or math.isnan(eta(r)):
                continue
            (gains_one if r.get("max_units_plus") == "1" else gains_more).append(eta(r) / eta(base))
        if rel and batch:
            notes.append(
                f"**Figure 11, batch vs orderly.** The two recruitment schemes are nearly identical on this grid: the "
                f"median relative difference of their efficiencies is {100 * median(rel):.2g} % (largest "
                f"{100 * max(rel):.2g} %). Read the two surfaces as one result, not as a comparison of the schemes.")
            notes.append(
                f"**Figure 11, the gain over the SEMU.** {len(one_mu)} of {len(batch)} batch lifts never recruit more "
                f"than one MU of the + bundle (`max_units_plus` = 1); there recruitment is simply a smaller actuator "
                f"(one MU instead of the SEMU's N-fold volume), and its median gain over the SEMU is "
                f"{median(gains_one):.2f}x. On the {len(gains_more)} lifts that recruit more MUs the median gain is "
                f"{median(gains_more):.2f}x. The overall \"about 3x\" comes mostly from the one-MU lifts, i.e. from "
                f"the grid's many light lifts, not from recruitment transitions.")
    if R.have("fig10", "summary.json"):
        runs = {r["name"]: r for r in read_json(R.p("fig10", "summary.json"))["runs"]}
        for scheme in ("batch", "orderly"):
            chat, ok = runs.get(f"{scheme}_under_eps"), runs.get(f"{scheme}_csf")
            if chat and ok and chat["chatter"] and chat["efficiency"] is not None and ok["efficiency"] is not None:
                higher = chat["efficiency"] > ok["efficiency"]
                notes.append(
                    f"**Chatter and efficiency ({scheme}).** The chattering run {chat['name']} has efficiency "
                    f"{chat['efficiency']:.3f} against {ok['efficiency']:.3f} for {ok['name']} (c_SF = 1.1)"
                    + (" — it looks *more* efficient" if higher else "") +
                    f". Venting is free in E6 (only inflow at P_sys is charged), so the {chat['reversals']['plus']} "
                    f"reversals of the + bundle cost almost nothing in E_in, while the jerks they cause are invisible "
                    f"in eta. Judge chatter by the reversal count and the chatter flag, not by efficiency.")
        marks, others = [], []
        for name, r in runs.items():
            plus = [t for t in r["transitions"] if t["bundle"] == "plus"]
            second = next((t for t in plus if t["from"] == 2 and t["to"] == 3), None)
            if second is not None:
                marks.append(f"{name} {second['t_s']:.2f} s")
            if len(plus) >= 2 and (plus[1]["from"], plus[1]["to"]) != (2, 3):
                others.append(f"{name}: {plus[1]['from']} -> {plus[1]['to']} at {plus[1]['t_s']:.2f} s")
        if marks:
            notes.append(
                "**Figure 10 insets.** Each inset is centred on the second recruitment transition, the + bundle's "
                "first change 2 -> 3 (" + ", ".join(marks) + "), not on its second state change"
                + (", which is a chatter reversal in " + "; ".join(others) if others else "") + ".")
    return notes


def main(argv):
    out_dir = argv[1] if len(argv) > 1 else "reports/out"
    manifest_path = os.path.join(out_dir, "manifest.json")
    if not os.path.exists(manifest_path):
        sys.stderr.write(f"report.py: {manifest_path} not found; run `famvr reproduce --out {out_dir}` first\n")
        return 2
    m = read_json(manifest_path)
    R = Report(out_dir)
    R.add("# famvr: reproduction of the variable-recruitment FAM study")
    R.add("")
    R.add(f"famvr {m['famvr_version']}, commit `{m['git_commit']}`"
          f"{', QUICK run (coarse grids, short runs)' if m.get('quick') else ''}; "
          f"{len(m['files'])} data files in {len(m['parts'])} parts, {m['total_wall_s']:.1f} s. "
          "Physics: docs/model.md (equations E1-E38). Every number below is read from the JSON/CSV files listed "
          "in `manifest.json`.")
    R.add("")
    if not R.figures:
        R.add("**No figures**: matplotlib was not found. Install it (`sudo apt-get install python3-matplotlib` or "
              "`make deps`) and run `/usr/bin/python3 reports/plot.py " + out_dir + "` then this script again "
              "(or `make reproduce`).")
        R.add("")

    R.add("## Parts")
    R.add("")
    R.table(["folder", "what", "wall time [s]", "files"],
            [(f"`{p['folder']}/`", p["description"], f"{p['wall_s']:.2f}", len(p["files"])) for p in m["parts"]])

    if R.have("anchors", "anchors.json"):
        R.add("## Anchors of docs/model.md section 3")
        R.add("")
        rows = read_json(R.p("anchors", "anchors.json"))["anchors"]
        R.table(["quantity", "study", "docs/model.md (its fits)", "famvr", "unit", "famvr vs study"],
                [(a["quantity"], fmt(a["study"]), fmt(a["model_md"]), f"{a['computed']:.2f}", a["unit"],
                  f"{100 * a['relative_difference']:+.3f} %") for a in rows])

    if R.have("fit", "fit.json"):
        R.add("## Fit of the synthetic characterization set")
        R.add("")
        fit = read_json(R.p("fit", "fit.json"))
        rows = []
        for name in ("blocked_force", "free_strain"):
            f = fit.get(name, {})
            if "rmse" in f:
                rows.append((name, f.get("model", ""), ", ".join(f"{c:.5g}" for c in f["coefficients"]),
                             fmt(f["rmse"]), fmt(f["r2"], 6), f["n"]))
        R.table(["curve", "model", "coefficients (ascending, P in Pa)", "RMSE", "R^2", "points"], rows)
        R.figure("fit.png")

    if R.have("sensitivity", "sensitivity_point.json"):
        R.add("## Sensitivity comparison (section 8)")
        R.add("")
        s = read_json(R.p("sensitivity", "sensitivity_point.json"))
        d_eps = 0.1 * s["free_strain_fit"] * s["dF_deps_fit"]["analytic"]
        d_f = 0.1 * s["blocked_force_fit_N"] * s["dF_dF_fit"]["analytic"]
        R.add(f"At P = {s['pressure_Pa'] / 1e3:g} kPa, eps = {s['strain']:g} (F = {s['force_N']:.2f} N): a 10 % "
              f"increase in eps_fit changes the force by {d_eps:.2f} N, a 10 % increase in F_fit by {d_f:.2f} N; "
              f"ratio **{s['ratio_eps_to_F_10pct']:.3f}**. The three methods (closed form, ceres::Jet, central "
              f"differences) agree to {s['max_relative_disagreement']:.1e} (relative).")
        R.add("")
        R.table(["derivative", "unit", "analytic", "autodiff", "finite difference"],
                [(q, s["field_units"][q], fmt(s[q]["analytic"], 6), fmt(s[q]["autodiff"], 6),
                  fmt(s[q]["finite_difference"], 6))
                 for q in ("dF_dkappa_F", "dF_dkappa_eps", "dF_dF_fit", "dF_deps_fit", "dF_dP")])
        R.figure("sensitivity_maps.png")

    if R.have("transition_map", "transition_map.json"):
        tm = read_json(R.p("transition_map", "transition_map.json"))
        R.add(f"## Table 2: recruitment transitions (strain {tm['strain']:g}, c_SF {tm['c_SF']:g})")
        R.add("")
        rows = []
        for r in tm["rows"]:
            jumps = "; ".join(f"{t['from']}->{t['to']}: {t['jump_N']:+.2f} N"
                              + (f", dwell {t['dwell_width_N']:.2f} N" if t["dwell_width_N"] > 0 else "")
                              for t in r["transitions"])
            rows.append((r["scheme"], r["scenario"], r["discontinuity_type"], r["direction"], r["effect"], jumps))
        R.table(["scheme", "controller model", "discontinuity", "direction", "effect on the plant",
                 "transitions (jump, dwell)"], rows)

    if R.have("control_map", "control_map.json"):
        R.add("## Figures 6 and 7: input/output maps")
        R.add("")
        R.figure("fig6_control_map_batch.png")
        R.figure("fig7_control_map_orderly.png")

    if R.have("force_strain", "force_strain.json"):
        R.add("## Figures 8 and 9: force-strain space")
        R.add("")
        fs = read_json(R.p("force_strain", "force_strain.json"))
        R.table(["scheme", "controller model", "largest gap [N]", "largest overlap [N]", "largest dwell [N]"],
                [(c["scheme"], c["scenario"], f"{c['max_gap_N']:.2f}", f"{c['max_overlap_N']:.2f}",
                  f"{c['max_dwell_width_N']:.2f}") for c in fs["curves"]])
        R.figure("fig8_force_strain_batch.png")
        R.figure("fig9_force_strain_orderly.png")

    if R.have("fig10", "summary.json"):
        R.add("## Figure 10: slow lift")
        R.add("")
        runs = read_json(R.p("fig10", "summary.json"))["runs"]
        R.table(["run", "scheme", "efficiency", "IAE [rad s]", "max error [deg]", "switches +/-", "reversals +/-",
                 "chatter"],
                [(r["name"], r["scheme"], fmt(r["efficiency"]), fmt(r["IAE_rad_s"]), fmt(r["max_abs_error_deg"]),
                  f"{r['switches']['plus']}/{r['switches']['minus']}",
                  f"{r['reversals']['plus']}/{r['reversals']['minus']}", "yes" if r["chatter"] else "no")
                 for r in runs])
        R.figure("fig10_batch.png")
        R.figure("fig10_orderly.png")

    if R.have("fig11", "results.csv"):
        R.add("## Figure 11: efficiency and IAE over lift duration and range")
        R.add("")
        rows = read_csv(R.p("fig11", "results.csv"))
        gain = efficiency_gain(rows)
        if gain:
            R.add("Efficiency gain of recruitment over SEMU, eta(scheme) / eta(SEMU) at the same lift:")
            R.add("")
            R.table(["scheme", "median", "min", "max", "grid points"],
                    [(s, f"{g[0]:.3f}", f"{g[1]:.3f}", f"{g[2]:.3f}", g[3]) for s, g in gain.items()])
        per_scheme = []
        for scheme in ("batch", "orderly", "semu"):
            sel = [r for r in rows if r["scheme"] == scheme]
            etas = sorted(float(r["efficiency"]) for r in sel if r["efficiency"] not in ("nan", ""))
            iaes = sorted(float(r["IAE_rad_s"]) for r in sel)
            if sel:
                per_scheme.append((scheme, len(sel), f"{etas[len(etas) // 2]:.3f}" if etas else "n/a",
                                   f"{iaes[len(iaes) // 2]:.4g}", sum(r["chatter"] in ("1", "true") for r in sel)))
        R.table(["scheme", "lifts", "median efficiency", "median IAE [rad s]", "chattering lifts"], per_scheme)
        R.figure("fig11_surfaces.png")

    notes = misleading_numbers(R)
    if notes:
        R.add("## Where a number could mislead")
        R.add("")
        for n in notes:
            R.add("- " + n)
        R.add("")

    if R.have("csf_design", "csf_curve.json"):
        R.add("## c_SF design curve")
        R.add("")
        c = read_json(R.p("csf_design", "csf_curve.json"))
        R.add(f"Smallest chatter-free c_SF in [{c['c_SF_lower']:g}, {c['c_SF_upper']:g}] (bisection to "
              f"{c['tolerance']:g}) over {c['trajectories']} lifts, per controller free-strain scale s_eps; "
              f"{c['simulations']} simulations.")
        R.add("")
        R.table(["s_eps", "required c_SF", "mean efficiency", "mean IAE [rad s]"],
                [(fmt(p["s_eps"]), fmt(p["required_c_SF"]) if p["chatter_free_in_range"] else
                  f"> {c['c_SF_upper']:g}", fmt(p["mean_efficiency"]), fmt(p["mean_IAE_rad_s"]))
                 for p in c["curve"]])
        R.figure("csf_design.png")

    import report_uq  # issue 15: robust c_SF, transition risk, lab planning

    uq_lines, uq_figures = report_uq.uncertainty_section(out_dir)
    for line in uq_lines:
        R.add(line)
    for name in uq_figures:
        R.figure(name)

    import report_gsa  # reports/report_gsa.py (issue 14)

    report_gsa.gsa_section(R, "gsa_lift")
    R.lines += report_switching.section(out_dir, R.figures)
    R.lines += air_comparison.section(out_dir, R.figures)
    R.lines += report_unequal.section(out_dir, R.figures)
    R.lines += report_resistive.section(out_dir, R.figures)
    import report_identify  # reports/report_identify.py (issue 31)

    R.lines += report_identify.section(out_dir, R.figures)

    R.add("## Files")
    R.add("")
    R.add("Every data file, relative to this folder (see `manifest.json` for inputs and settings):")
    R.add("")
    for p in m["parts"]:
        R.add(f"- `{p['folder']}/`: " + ", ".join(f"`{os.path.basename(f)}`" for f in p["files"]))
    R.add("")
    path = os.path.join(out_dir, "REPORT.md")
    with open(path, "w") as f:
        f.write("\n".join(R.lines))
    print(f"report.py: wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
