"""REPORT.md section of the anti-chatter comparison (issue 18; docs/model.md section 12), from the
files of `famvr anti-chatter` in OUT/anti_chatter. Called by report.py:

    report_switching.section(out_dir, figures) -> list of markdown lines

Standard library only; every number is read from famvr's output.
"""

import math
import os

from _common import fmt, markdown_table, num, read_csv, read_json

NEAR_FREE_STRAIN = "near_free_strain"


def _aggregate(rows, near):
    groups = {}
    for r in rows:
        if (NEAR_FREE_STRAIN in r["trajectory"]) != near:
            continue
        groups.setdefault((num(r["s_eps"]), r["scheme"], r["rule"]), []).append(r)
    out = {}
    for key, g in groups.items():
        etas = [num(r["efficiency"]) for r in g if not math.isnan(num(r["efficiency"]))]
        out[key] = {
            "members": len(g),
            "chatter": sum(r["chatter"] == "1" for r in g),
            "reversals": sum(int(r["reversals_plus"]) + int(r["reversals_minus"]) for r in g),
            "IAE": sum(num(r["IAE_rad_s"]) for r in g) / len(g),
            "efficiency": sum(etas) / len(etas) if etas else math.nan,
            "max_error": max(num(r["max_abs_error_deg"]) for r in g),
            "value": num(g[0]["value"]),
            "variable": g[0]["variable"],
            "found": g[0]["chatter_free_in_range"] == "1",
        }
    return out


def _value_text(v):
    if v["variable"] == "":
        return "-"
    text = fmt(v["value"], 3) + (" s" if v["variable"] == "min_dwell_s" else "")
    return text if v["found"] else f"none in range (at {text})"


def _table(lines, header, rows):
    lines += markdown_table(header, rows)


def _figure(lines, figures, name):
    if name in figures:
        lines += [f"![{name}](figures/{name})", "", f"*{figures[name]}*", ""]


def _winners(table, schemes, s_eps_values):
    """Per scheme and s_eps, the chatter-free rule with the lowest mean IAE and the one with the highest
    mean efficiency (among rules other than 'none' when 'none' chatters)."""
    out = {}
    for scheme in schemes:
        for s in s_eps_values:
            cands = {k[2]: v for k, v in table.items() if k[0] == s and k[1] == scheme and v["chatter"] == 0}
            if not cands:
                out[(scheme, s)] = None
                continue
            best_iae = min(cands, key=lambda r: cands[r]["IAE"])
            best_eta = max(cands, key=lambda r: (cands[r]["efficiency"] if not math.isnan(cands[r]["efficiency"])
                                                 else -1))
            out[(scheme, s)] = (best_iae, best_eta)
    return out


def section(out_dir, figures):
    folder = os.path.join(out_dir, "anti_chatter")
    if not os.path.exists(os.path.join(folder, "anti_chatter.csv")):
        return []
    meta = read_json(os.path.join(folder, "anti_chatter.json"))
    rows = read_csv(os.path.join(folder, "anti_chatter.csv"))
    schemes = meta["schemes"]
    s_eps_values = sorted(meta["s_eps"])
    rules = ["none"] + [r["name"] for r in meta["rules"]]
    lines = ["## Anti-chatter switching rules: hysteresis and minimum dwell vs c_SF", ""]
    lines.append(
        "The study prevents chatter only by inflating the controller's free-strain fit (c_SF, section 7). "
        "docs/model.md section 12 adds two switching rules: a hysteresis band h on de-recruitment (a bundle in "
        "state n drops only when F_des < (n-1)(1-h) F_max, X1-X3) and a minimum dwell t_d (a down-switch waits "
        "t_d after the last state change, X4); up-switches and venting are never delayed, and with h = t_d = 0 "
        "the controller is E23 bit for bit. `famvr anti-chatter --study studies-data/anti_chatter.json` finds, for "
        "each s_eps and scheme, the smallest value of each rule for which no lift of the design set chatters "
        "(tune-csf's bisection), then simulates the evaluation set there "
        f"({meta['simulations']} simulations, {fmt(meta['wall_s'], 3)} s).")
    lines.append("")
    lines.append("Design set: " + ", ".join(meta["evaluation_labels"][:-1]) + "; the evaluation set adds "
                 f"`{meta['evaluation_labels'][-1]}`. Rules: " +
                 "; ".join(f"{r['name']} ({r['variable']} in [{r['lower']:g}, {r['upper']:g}]"
                           + (", " + ", ".join(f"{k} = {v}" for k, v in r["fixed"].items()) if r["fixed"] else "")
                           + ")" for r in meta["rules"]) + ".")
    lines.append("")
    table = _aggregate(rows, near=False)
    for scheme in schemes:
        lines.append(f"**{scheme}**, over the design lifts (chatter: lifts that chatter of "
                     f"{next(v['members'] for k, v in table.items() if k[1] == scheme)}; reversals summed over both "
                     "bundles and the lifts; IAE and efficiency: means; max error: the largest):")
        lines.append("")
        body = []
        for s in s_eps_values:
            for rule in rules:
                v = table.get((s, scheme, rule))
                if v is None:
                    continue
                body.append((fmt(s, 3), rule, _value_text(v), v["chatter"], v["reversals"], fmt(v["IAE"]),
                             fmt(v["efficiency"]), fmt(v["max_error"])))
        _table(lines, ["s_eps", "rule", "design value", "chatter", "reversals", "mean IAE [rad s]",
                       "mean efficiency", "max error [deg]"], body)
    _figure(lines, figures, "anti_chatter_design.png")
    _figure(lines, figures, "anti_chatter_comparison.png")

    near = _aggregate(rows, near=True)
    if near:
        lines.append(f"**Near the controller model's own free strain** (`{meta['evaluation_labels'][-1]}`, each rule "
                     "at its design value from the design set):")
        lines.append("")
        body = []
        for scheme in schemes:
            for s in s_eps_values:
                for rule in rules:
                    v = near.get((s, scheme, rule))
                    if v is not None:
                        body.append((scheme, fmt(s, 3), rule, _value_text(v), "yes" if v["chatter"] else "no",
                                     v["reversals"], fmt(v["IAE"]), fmt(v["efficiency"]), fmt(v["max_error"])))
        _table(lines, ["scheme", "s_eps", "rule", "value", "chatter", "reversals", "IAE [rad s]", "efficiency",
                       "max error [deg]"], body)
    lines += findings(table, near, schemes, s_eps_values, rules)
    return lines


def _get(table, s, scheme, rule, key):
    v = table.get((s, scheme, rule))
    return v[key] if v is not None else math.nan


def findings(table, near, schemes, s_eps_values, rules):
    """The paragraph on which rule wins where, from the numbers above."""
    lines = []
    winners = _winners(table, schemes, s_eps_values)
    per = []
    for scheme in schemes:
        parts = []
        for s in s_eps_values:
            w = winners[(scheme, s)]
            if w is None:
                parts.append(f"s_eps {s:g}: no chatter-free rule")
            elif _get(table, s, scheme, "none", "chatter") == 0:
                parts.append(f"s_eps {s:g}: none needed")
            else:
                parts.append(f"s_eps {s:g}: lowest IAE {w[0]}, highest efficiency {w[1]}")
        per.append(f"{scheme}: " + "; ".join(parts))
    lines.append("**Which rule wins where.** Among the chatter-free rules per s_eps (design lifts): " +
                 ". ".join(per) + ".")
    lines.append("")
    worst = [s for s in s_eps_values if _get(table, s, schemes[0], "none", "chatter") > 0]
    if worst and "hysteresis" in rules and "c_SF" in rules and "dwell" in rules:
        s0 = worst[len(worst) // 2]
        sch = schemes[0]
        lines.append(
            f"c_SF removes the cause: it moves the controller's free strain back over the true one, so the jump up at "
            f"the transition (section 9) disappears, the lifts make no reversal at all and IAE falls to the corrected "
            f"controller's level (at s_eps = {s0:g}, {sch}: c_SF = {fmt(_get(table, s0, sch, 'c_SF', 'value'), 3)}, "
            f"{_get(table, s0, sch, 'c_SF', 'reversals')} reversals, mean IAE "
            f"{fmt(_get(table, s0, sch, 'c_SF', 'IAE'))} rad s vs {fmt(_get(table, s0, sch, 'none', 'IAE'))} "
            f"without a rule) at the same efficiency. The hysteresis band and the dwell only slow the switching down: "
            f"they make the lifts chatter-free by section 10's definition (fewer than 4 reversals within 0.1 s) but "
            f"the gap in the force-strain space stays, the bundle still cycles across the transition "
            f"({_get(table, s0, sch, 'hysteresis', 'reversals')} reversals with h = "
            f"{fmt(_get(table, s0, sch, 'hysteresis', 'value'), 3)}, "
            f"{_get(table, s0, sch, 'dwell', 'reversals')} with t_d = {fmt(_get(table, s0, sch, 'dwell', 'value'), 3)} s) "
            f"and IAE stays where it was without a rule ({fmt(_get(table, s0, sch, 'hysteresis', 'IAE'))} and "
            f"{fmt(_get(table, s0, sch, 'dwell', 'IAE'))} rad s). They are the rules to use when the free-strain fit "
            f"cannot be trusted or changed (they need no model of the error and cost little efficiency), and where "
            f"the switching rate, not the tracking, is the concern. The dwell has two limits: it never postpones "
            f"venting or an up-switch, so where the cycling runs through those (the largest errors) no t_d <= "
            f"0.5 s helps, and its design value is not monotone in s_eps (chatter is not monotone in t_d; the "
            f"bisection then reports a verified chatter-free value, not necessarily the smallest). A small c_SF "
            f"with a band (c_SF_1.05+hysteresis) needs a much smaller h than the band alone and at mild errors "
            f"(s_eps >= 0.95) c_SF = 1.05 alone is enough, but it costs IAE where no error exists (s_eps = 1: "
            f"{fmt(_get(table, 1.0, sch, 'c_SF_1.05+hysteresis', 'IAE'))} vs "
            f"{fmt(_get(table, 1.0, sch, 'none', 'IAE'))} rad s).")
        lines.append("")
    if "orderly" in schemes and "batch" in schemes and "hysteresis" in rules:
        cmp = [(s, _get(table, s, "batch", "hysteresis", "value"), _get(table, s, "orderly", "hysteresis", "value"))
               for s in worst]
        lines.append(
            "Orderly's force floor inside the band: a batch bundle held in state n by the band still meets the demand "
            "(n MUs at n F_c(P) = F_des), while orderly keeps n-1 MUs at P_sys and the n-th at its threshold, so it "
            "produces at least (n-1) F_max and over-produces by (n-1) F_max - F_des, up to (n-1) h F_max at the "
            "bottom of the band (section 12; the falling branch of `transition-map --hysteresis h` shows it as a jump "
            "down of k h F_max at each k+1 -> k with the corrected controller). The surplus pushes the arm past the "
            "reference when the demand falls, so orderly needs the wider band (h batch / orderly: " +
            ", ".join(f"s_eps {s:g}: {fmt(b, 3)} / {fmt(o, 3)}" for s, b, o in cmp) +
            ") and cycles more with the band or the dwell at mild errors.")
        lines.append("")
    if near:
        others = [k for k in near if k[2] not in ("none", "c_SF") and k[0] < 1.0]
        still = [k for k in others if near[k]["chatter"] > 0]
        csf_rows = [k for k in near if k[2] == "c_SF"]
        lines.append(
            "Near the controller model's own free strain no band on F_max helps. Figure 10's 0 -> 42 deg lift ends "
            "where the under-estimating controller's free strain lies (s_eps eps_fit(P_sys) l0 / r_pulley), so its "
            "F_max tends to 0 (or below) and E23 (and X1, which the band leaves alone) sends every MU to P_sys for "
            "the smallest positive demand; the plant, which still has force there, overshoots, the demand turns "
            "negative and the bundle vents, so the state cycles between 0 and N -- venting and an up-switch, the two "
            "moves that no band on F_max and no dwell may delay (section 12): "
            f"{len(still)} of the "
            f"{len(others)} rule settings with s_eps < 1 other than c_SF still chatter on it, with reversals in "
            "the thousands at the larger errors (table above). c_SF at its design value is chatter-free on it in "
            f"{sum(1 for k in csf_rows if near[k]['chatter'] == 0)} of {len(csf_rows)} cases: it is the only rule "
            "that moves the model's free strain past the lift's end. We report this case rather than tune around "
            "it: the design values above come from a set that stops at 36 deg.")
        lines.append("")
    return lines
