"""REPORT.md text of the uncertainty parts (issue 15): the robust c_SF of the fit, its cost,
the slow lifts' chatter next to the static jump-up probability, and the lab planning curve.

uncertainty_section(out_dir) returns (markdown lines, figure names in order). Standard library
only; every number is read from famvr's files.
"""

import os

from _common import fmt, num, read_csv, read_json


def uncertainty_section(out_dir):
    lines, figures = [], []
    folder = os.path.join(out_dir, "robust_csf")
    if os.path.exists(os.path.join(folder, "robust_csf.json")):
        j = read_json(os.path.join(folder, "robust_csf.json"))
        i = j["inputs"]
        lines += ["## Robust c_SF for the fit's uncertainty", ""]
        lines.append(
            f"Plants drawn from the covariance of the fit `{os.path.basename(i['fit'])}` ({i['draws']} draws, "
            f"{j['draws_rejected']} rejected), the controller on the nominal fit, {i['trajectories']} lifts; a draw "
            f"chatters when any of its lifts does, so the trials are the {i['draws']} draws (X17): chatter "
            f"probability with its Wilson 95 % interval and one-sided 95 % Clopper-Pearson bound at each c_SF on the "
            f"same draws. Robust c_SF at alpha = {i['alpha']:g} (the smallest whose Clopper-Pearson bound is <= "
            f"alpha, X18): **{fmt(j['robust_c_SF'])}**; the deterministic tune-csf answer on the nominal plant: "
            f"{fmt(j['deterministic']['c_SF'])}.")
        shift = j.get("rejection_shift")
        if shift:
            lines.append("")
            lines.append(f"Rejection of unphysical draws (X11): mean F_fit(P_sys) of the accepted draws "
                         f"{fmt(shift['mean_F_fit_N'])} N against the nominal {fmt(shift['nominal_F_fit_N'])} N "
                         f"(standard error {fmt(shift['F_fit_standard_error_N'], 2)} N), mean eps_fit(P_sys) "
                         f"{fmt(shift['mean_eps_fit'], 4)} against {fmt(shift['nominal_eps_fit'], 4)} (standard error "
                         f"{fmt(shift['eps_fit_standard_error'], 2)}).")
        lines.append("")
        header = ["c_SF", "role", "P(chatter) over draws", "Wilson 95 %", "Clopper-Pearson bound", "mean IAE [rad s]",
                  "mean efficiency"]
        table = []
        for role, p in (("1 (no safety factor)", j.get("at_c_SF_1")),
                        ("deterministic (tune-csf)", j["deterministic"].get("over_draws")),
                        ("robust (X18)", j.get("at_robust_c_SF"))):
            if p:
                table.append([fmt(p["c_SF"]), role, fmt(p["p_chatter"], 3),
                              f"[{fmt(p['p_low'], 3)}, {fmt(p['p_high'], 3)}]", fmt(p.get("p_upper_cp"), 3),
                              fmt(p["mean_IAE_rad_s"]), fmt(p["mean_efficiency"])])
        lines.append("| " + " | ".join(header) + " |")
        lines.append("|" + "---|" * len(header))
        lines += ["| " + " | ".join(r) + " |" for r in table]
        lines.append("")
        lifts = [t for t in j["lifts"] if t["crossings"]]
        slow = max((t["duration_s"] for t in lifts), default=None)
        if slow is not None:
            sel = [t for t in lifts if t["duration_s"] == slow]
            lines.append(f"Slowest lifts ({slow:g} s): closed-loop chatter frequency next to the static jump-up "
                         "probability at the transitions they cross (X19, union over the crossings, same draws):")
            lines.append("")
            lines.append("| scheme | c_SF | closed-loop P(chatter) | static P(jump up) |")
            lines.append("|---|---|---|---|")
            for t in sel:
                lines.append(f"| {t['scheme']} | {fmt(t['c_SF'])} | {fmt(t['p_chatter'], 3)} | "
                             f"{fmt(t['p_static_jump_up'], 3)} |")
            lines.append("")
        figures.append("robust_csf.png")
    tr = os.path.join(out_dir, "transition_risk", "transition_risk.json")
    if os.path.exists(tr):
        j = read_json(tr)
        lines += ["## Static transition risk", ""]
        lines.append(f"{j['inputs']['draws']} draws of the fit, {len(j['inputs']['strains'])} strains: the largest "
                     "jump-up probability over transitions and strains per scheme and c_SF, the median and 95th "
                     "percentile of the jump there (X19: near eps = 0 the jumps are tiny and of either sign, so "
                     "P(jump up) alone says little), and the largest probability of a jump up above the threshold "
                     "(1 % of the state's F_max unless --min-jump-N is given).")
        lines.append("")
        lines.append("| c_SF | scheme | max P(jump up) | at transition | strain | jump median [N] | jump p95 [N] "
                     "| max P(jump up > threshold) | at transition, strain | threshold [N] |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|")
        for w in j["max_jump_up"]:
            above = (f"{w['above_from']} -> {w['above_to']}, {fmt(w['above_strain'], 3)}"
                     if "above_from" in w else "n/a")
            lines.append(f"| {fmt(w['c_SF'])} | {w['scheme']} | {fmt(w['max_p_jump_up'], 3)} | "
                         f"{w['from']} -> {w['to']} | {fmt(w['strain'], 3)} | {fmt(w.get('jump_median_N'), 3)} | "
                         f"{fmt(w.get('jump_p95_N'), 3)} | {fmt(w.get('max_p_jump_up_above'), 3)} | {above} | "
                         f"{fmt(w.get('above_min_jump_N'), 3)} |")
        lines.append("")
        figures.append("transition_risk.png")
    plan = os.path.join(out_dir, "plan", "plan.csv")
    if os.path.exists(plan):
        rows = read_csv(plan)
        lines += ["## Planning the lab work", ""]
        lines.append("Static safe c_SF (median over replicate synthetic data sets) versus the characterization "
                     "points per curve and the noise (multiples of 2 N and 0.002):")
        lines.append("")
        scales = sorted({r["noise_scale"] for r in rows}, key=float)
        points = sorted({int(r["points"]) for r in rows})
        lines.append("| points | " + " | ".join(f"noise x {float(s):g}" for s in scales) + " |")
        lines.append("|" + "---|" * (len(scales) + 1))
        for n in points:
            cells = []
            for s in scales:
                vals = sorted(float(r["static_safe_c_SF"]) for r in rows
                              if int(r["points"]) == n and r["noise_scale"] == s)
                cells.append(fmt(vals[len(vals) // 2]) if vals else "n/a")
            lines.append(f"| {n} | " + " | ".join(cells) + " |")
        lines.append("")
        cal = os.path.join(out_dir, "plan", "plan_calibration.csv")
        if os.path.exists(cal):
            crow = read_csv(cal)
            lines.append("Calibration (X24): of the replicates with a safe c_SF, the fraction that is truly safe "
                         "for the known truth (truth as the plant, the replicate's fit x its safe c_SF as the "
                         "controller: no jump up at the lift's transitions), with its Wilson 95 % interval:")
            lines.append("")
            lines.append("| points | noise | truly safe / claims | calibration | 95 % interval | below 1 - alpha |")
            lines.append("|---|---|---|---|---|---|")
            for r in crow:
                flag = "**below**" if r["below_target"] == "1" else "no"
                lines.append(f"| {r['points']} | x {float(r['noise_scale']):g} | {r['truly_safe']} / {r['claims']} | "
                             f"{fmt(num(r['calibration']), 3)} | [{fmt(num(r['calibration_low']), 3)}, "
                             f"{fmt(num(r['calibration_high']), 3)}] | {flag} |")
            below = [r for r in crow if r["below_target"] == "1"]
            lines.append("")
            if below:
                lines.append("The calibration falls below 1 - alpha = " + fmt(float(below[0]["target"]), 3) + " at " +
                             ", ".join(f"{r['points']} points, noise x {float(r['noise_scale']):g}" for r in below) +
                             ": there the safe c_SF is optimistic.")
            else:
                lines.append("The calibration is at least 1 - alpha at every (points, noise).")
            lines.append("")
        figures.append("plan_characterization.png")
    return lines, figures
