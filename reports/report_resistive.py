"""REPORT.md section on the resistive forces of compressed MUs (issue 30; docs/model.md section 17),
from the files `famvr reproduce` writes in OUT/resistive/: resistive.json (the actuator and the
folders), force_strain/{fixed_end,tendon}/, transition_map/{fixed_end_modelled,fixed_end_ignored,tendon}/,
fig10/ (the Figure 10 lift) and fig11/NAME/ (the variants of studies-data/resistive_fig11.json).
Called by report.py and plot_resistive.py:

    report_resistive.section(out_dir, figures) -> list of markdown lines
    report_resistive.load(folder) -> {"meta", "force_strain", "maps", "fig10", "fig11"} or None

Standard library only. Every number is read from famvr's output, and every sentence that compares
two results is chosen by comparing the numbers it quotes (nothing here is fixed text about the
results: a changed model or actuator changes the words).
"""

import math
import os

from _common import fmt, markdown_table, num, read_csv, read_json

MAPS = ["tendon", "fixed_end_modelled", "fixed_end_ignored"]
VARIANTS = ["fixed_end_modelled", "fixed_end_ignored", "tendon"]
SCHEMES = ["batch", "orderly", "semu"]
D_KEY, R_KEY = "trajectory.duration_s", "trajectory.range_deg"
# Relative agreement below which two numbers of famvr's output are called "the same" in the text.
SAME = 1e-6


def load(folder):
    index = os.path.join(folder, "resistive.json")
    if not os.path.exists(index):
        return None
    meta = read_json(index)
    data = {"meta": meta, "force_strain": {}, "maps": {}, "fig10": None, "fig11": {}}
    for name in ("fixed_end", "tendon"):
        p = os.path.join(folder, "force_strain", name, "force_strain.json")
        if os.path.exists(p):
            data["force_strain"][name] = read_json(p)
    for name in MAPS:
        p = os.path.join(folder, "transition_map", name, "transition_map.json")
        if os.path.exists(p):
            data["maps"][name] = read_json(p)
    p = os.path.join(folder, "fig10", "summary.json")
    if os.path.exists(p):
        data["fig10"] = read_json(p)
    for name in VARIANTS:
        p = os.path.join(folder, "fig11", name, "results.csv")
        if os.path.exists(p):
            data["fig11"][name] = read_csv(p)
    return data


def same(a, b):
    return abs(a - b) <= SAME * max(1.0, abs(a), abs(b))


def median(values):
    v = sorted(x for x in values if not math.isnan(x))
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else 0.5 * (v[mid - 1] + v[mid])


def pct(a, b):
    """100 (a - b) / b as text with its sign."""
    return f"{100 * (a - b) / b:+.1f} %" if b else "n/a"


def curve(fs, scheme="batch", scenario="corrected"):
    return next(c for c in fs["curves"] if c["scheme"] == scheme and c["scenario"] == scenario)


def highest_forces_at(c, strain):
    """The grid point nearest to `strain`: (its strain, [highest force of state n or nan])."""
    p = min(c["points"], key=lambda q: abs(q["strain"] - strain))
    return p["strain"], [s["highest_force_N"] if s.get("produced") else math.nan for s in p["states"]]


# ---------------------------------------------------------------- force-strain space
def _force_strain_lines(data, L):
    fs = data["force_strain"]
    if not {"fixed_end", "tendon"} <= set(fs):
        return
    fixed, tendon = curve(fs["fixed_end"]), curve(fs["tendon"])
    free_f, free_t = fixed["state_free_strain"], tendon["state_free_strain"]
    strain, f_fixed = highest_forces_at(fixed, 0.15)
    _, f_tendon = highest_forces_at(tendon, 0.15)
    units = len(free_f)
    L.append("### Force-strain space (Figures 8 and 9 with the net forces)")
    L.append("")
    L.append("Batch, corrected controller: the highest force of each state (its MUs at P_sys) and the strain "
             "where it reaches 0 (the state's free strain).")
    L.append("")
    rows = []
    for n in range(units):
        loss = f_tendon[n] - f_fixed[n]
        vented = units - (n + 1)
        rows.append((n + 1, vented, f"{free_t[n]:.4f}", f"{free_f[n]:.4f}", fmt(f_tendon[n]), fmt(f_fixed[n]),
                     fmt(loss), fmt(loss / vented) if vented else "-"))
    L += markdown_table(["state n", "vented MUs", "free strain, tendon", "free strain, fixed end",
                         f"highest force at eps = {strain:.3g}, tendon [N]", "fixed end [N]", "loss [N]",
                         "loss per vented MU [N]"], rows)
    per_mu = [(f_tendon[n] - f_fixed[n]) / (units - n - 1) for n in range(units - 1)]
    full_same = same(f_tendon[-1], f_fixed[-1]) and same(free_t[-1], free_f[-1])
    text = []
    if all(f < t for f, t in zip(free_f[:-1], free_t[:-1])):
        text.append(f"In a fixed-end bundle every state with a vented MU stops pulling at a smaller strain (state 1 at "
                    f"eps = {free_f[0]:.4f} instead of {free_t[0]:.4f}): the vented MUs push back once the bundle "
                    f"contracts past their free strain (0 at P = 0).")
    ordered = all(a < b for a, b in zip(free_f, free_f[1:]))
    if ordered:
        text.append("The free strain falls as fewer MUs are active (" +
                    " < ".join(f"{x:.4f}" for x in free_f) + ").")
    if per_mu and all(same(x, per_mu[0]) or abs(x - per_mu[0]) < 1e-6 * abs(per_mu[0]) + 1e-9 for x in per_mu):
        text.append(f"At eps = {strain:.3g} each state loses {fmt(per_mu[0])} N per vented MU (the vented MU's "
                    f"resistance R(0, eps)), the same in every state.")
    elif per_mu:
        text.append(f"At eps = {strain:.3g} the loss per vented MU differs between states (" +
                    ", ".join(fmt(x) for x in per_mu) + " N).")
    if full_same:
        text.append("With every MU active no MU is vented and the two bundles are the same.")
    L.append(" ".join(text))
    L.append("")


# ---------------------------------------------------------------- Table 2
def _jumps(row):
    return [t["jump_N"] if t["discontinuity_type"] in ("jump", "mixed") else 0.0 for t in row["transitions"]]


def _cell(row):
    j = _jumps(row)
    return f"{row['effect']} (" + ", ".join(f"{x:+.2f} N" if x else "0" for x in j) + ")"


def _up(row):
    return any(x > 0 for x in _jumps(row))


def _table2_lines(data, L):
    maps = data["maps"]
    if not {"fixed_end_modelled", "fixed_end_ignored"} <= set(maps):
        return
    names = [m for m in MAPS if m in maps]
    first = maps[names[0]]
    L.append(f"### Table 2 with the resistance modelled and ignored (strain {first['strain']:g}, "
             f"c_SF {first['c_SF']:g})")
    L.append("")
    L.append("| scheme | controller model | " + " | ".join(names) + " |")
    L.append("|---|---|" + "---|" * len(names))
    by = {m: {(r["scheme"], r["scenario"]): r for r in maps[m]["rows"]} for m in names}
    keys = [(r["scheme"], r["scenario"]) for r in first["rows"]]
    for k in keys:
        L.append(f"| {k[0]} | {k[1]} | " + " | ".join(_cell(by[m][k]) for m in names) + " |")
    L.append("")
    ign, mod = by["fixed_end_ignored"], by["fixed_end_modelled"]
    ten = by.get("tendon", {})
    text = []
    up_count = {m: sum(_up(r) for r in by[m].values()) for m in names}
    text.append("Rows whose transitions jump up (the chatter risk of section 9): " +
                ", ".join(f"{up_count[m]} of {len(keys)} {m}" for m in names) + ".")
    corrected = [(s, ign[(s, "corrected")]) for s in ("batch", "orderly") if (s, "corrected") in ign]
    jumps = [x for _, r in corrected for x in _jumps(r)]
    if jumps and all(x > 0 for x in jumps):
        equal = all(same(x, jumps[0]) for x in jumps)
        text.append("Ignored, the corrected controller's up-transitions jump up by " +
                    (f"{jumps[0]:+.2f} N each" if equal else ", ".join(f"{x:+.2f}" for x in jumps) + " N") +
                    " (batch and orderly): each newly recruited MU stops resisting, and the controller did not "
                    "count its resistance.")
    smooth_mod = [s for s in ("batch", "orderly") if (s, "corrected") in mod and not any(_jumps(mod[(s, "corrected")]))]
    if smooth_mod:
        text.append("Modelled (X27, X28), the corrected controller is smooth again (" + " and ".join(smooth_mod) + ").")
    for scheme in ("batch", "orderly"):
        rows = [k for k in keys if k[0] == scheme]
        smooth = [k for k in rows if not any(_jumps(mod[k]))]
        if len(smooth) == len(rows):
            text.append(f"{scheme.capitalize()} with the resistance modelled is smooth in all {len(rows)} scenarios.")
    # Where modelling does not help: the modelled controller still jumps up.
    still = [k for k in keys if _up(mod[k])]
    if still:
        parts = []
        for k in still:
            m = max(_jumps(mod[k]))
            t = max(_jumps(ten[k])) if k in ten else math.nan
            parts.append(f"{k[0]} {k[1]} {m:+.2f} N" + (f" (tendon {t:+.2f} N)" if not math.isnan(t) else ""))
        larger = [k for k in still if k in ten and max(_jumps(mod[k])) > max(_jumps(ten[k])) + 1e-9]
        text.append("Modelling does not remove the jumps of a wrong fit: " + "; ".join(parts) + " still jump up" +
                    (", larger than with tendons in " + str(len(larger)) + " of them (the scale error of the "
                     "controller's eps_fit also misplaces its modelled resistance)" if larger else "") + ".")
    L.append(" ".join(text))
    L.append("")


# ---------------------------------------------------------------- Figure 10
def _mounting(run):
    return "tendon" if "tendon" in run["name"] else "fixed end"


def _resistance(run):
    return run.get("resistive", {}).get("resistance", "-")


def _bulge(run):
    return run.get("resistive", {}).get("max_bulge_mm", math.nan)


def _fig10_lines(data, L, l0_m):
    s = data["fig10"]
    if not s:
        return
    runs = {r["name"]: r for r in s["runs"]}
    L.append("### Figure 10 lift with fixed-end and tendon bundles")
    L.append("")
    L += markdown_table(
        ["run", "mounting", "resistance", "efficiency", "E_in [J]", "W_out [J]", "IAE [rad s]", "switches +",
         "chatter", "max bulge [mm]"],
        [(r["name"], _mounting(r), _resistance(r), fmt(r["efficiency"]), fmt(r["E_in_J"]), fmt(r["W_out_J"]),
          fmt(r["IAE_rad_s"]), r["switches"]["plus"], "yes" if r["chatter"] else "no",
          fmt(_bulge(r)) if not math.isnan(_bulge(r)) else "- (R = 0)") for r in s["runs"]])
    text = []
    for scheme in ("batch", "orderly"):
        m, i, t = (runs.get(f"{scheme}_{v}") for v in ("fixed_end_modelled", "fixed_end_ignored", "tendon"))
        if not (m and i and t):
            continue
        sw = lambda r: r["switches"]["plus"] + r["switches"]["minus"]  # noqa: E731
        part = f"**{scheme}:** modelled, {sw(m)} switches" + (" (as with tendons)" if sw(m) == sw(t) else
                                                              f" (tendons {sw(t)})")
        part += ", chatter" if m["chatter"] else ", no chatter"
        part += f"; ignored, {sw(i)} switches" + (", chatter" if i["chatter"] else ", no chatter")
        part += f" and an IAE {i['IAE_rad_s'] / m['IAE_rad_s']:.3g} times the modelled one."
        if m["E_in_J"] > t["E_in_J"]:
            part += (f" Modelling does not remove the resistance's cost: E_in {fmt(m['E_in_J'])} J against "
                     f"{fmt(t['E_in_J'])} J with tendons ({pct(m['E_in_J'], t['E_in_J'])}; W_out "
                     f"{fmt(m['W_out_J'])} J against {fmt(t['W_out_J'])} J), efficiency {fmt(m['efficiency'])} "
                     f"against {fmt(t['efficiency'])}: the active MUs also push the vented ones.")
        if i["chatter"] and not m["chatter"] and i["efficiency"] > m["efficiency"]:
            part += (f" The chattering ignored run looks more efficient ({fmt(i['efficiency'])} against "
                     f"{fmt(m['efficiency'])}): venting is free in E6, so judge it by its switches.")
        text.append(part)
    bulges = {n: _bulge(r) for n, r in runs.items() if not math.isnan(_bulge(r))}
    if bulges:
        lo, hi = min(bulges.values()), max(bulges.values())
        spread = "the same in every fixed-end run" if same(lo, hi) or hi - lo < 1e-3 * hi else \
            f"{fmt(lo)}-{fmt(hi)} mm over the fixed-end runs"
        part = (f"The largest bulge (X29) is {fmt(hi)} mm, {spread}: it follows the bundle's strain, i.e. the lift, "
                "so modelling the resistance does not reduce it (only tendons, R = 0, remove it).")
        if l0_m and hi > 0:
            part += (f" It is {hi / (1e3 * l0_m):.2f} l0 for l0 = {1e3 * l0_m:g} mm: X29 is a small-delta "
                     "formula, so read it as a flag of a strong bow, not a measurement.")
        text.append(part)
    L += [t + "\n" for t in text]


# ---------------------------------------------------------------- Figure 11
def _stats(rows, scheme):
    r = [x for x in rows if x["scheme"] == scheme]
    return {
        "points": len(r),
        "median_eta": median([num(x["efficiency"]) for x in r]),
        "median_iae": median([num(x["IAE_rad_s"]) for x in r]),
        "chatter": sum(x["chatter"] in ("1", "true") for x in r),
        "median_bulge": median([num(x["max_bulge_mm"]) for x in r]) if r and "max_bulge_mm" in r[0] else math.nan,
        "max_bulge": max((num(x["max_bulge_mm"]) for x in r), default=math.nan) if r and "max_bulge_mm" in r[0]
        else math.nan,
    }


def _grid(rows, scheme, metric):
    return {(num(r[D_KEY]), num(r[R_KEY])): num(r[metric]) for r in rows if r["scheme"] == scheme}


def _fig11_lines(data, L):
    g = data["fig11"]
    if not g:
        return
    L.append("### Figure 11 grid with fixed-end and tendon bundles")
    L.append("")
    rows = []
    for v in VARIANTS:
        if v not in g:
            continue
        for s in SCHEMES:
            st = _stats(g[v], s)
            if st["points"]:
                rows.append((v, s, st["points"], fmt(st["median_eta"]), fmt(st["median_iae"]), st["chatter"],
                             fmt(st["median_bulge"]) if not math.isnan(st["median_bulge"]) else "- (R = 0)",
                             fmt(st["max_bulge"]) if not math.isnan(st["max_bulge"]) else "-"))
    L += markdown_table(["variant", "scheme", "lifts", "median efficiency", "median IAE [rad s]", "chattering lifts",
                         "median max bulge [mm]", "largest bulge [mm]"], rows)
    if not {"fixed_end_modelled", "fixed_end_ignored", "tendon"} <= set(g):
        return
    text = []
    for s in ("batch", "orderly"):
        m, i, t = (_stats(g[v], s) for v in ("fixed_end_modelled", "fixed_end_ignored", "tendon"))
        gm, gi, gt = (_grid(g[v], s, "efficiency") for v in ("fixed_end_modelled", "fixed_end_ignored", "tendon"))
        im, ii = _grid(g["fixed_end_modelled"], s, "IAE_rad_s"), _grid(g["fixed_end_ignored"], s, "IAE_rad_s")
        keys = [k for k in gm if k in gt and k in gi]
        below_tendon = sum(gm[k] < gt[k] for k in keys if not math.isnan(gm[k]) and not math.isnan(gt[k]))
        ratio = median([gm[k] / gt[k] for k in keys if gt[k] > 0])
        worse_iae = sum(im[k] > ii[k] * (1 + 1e-9) for k in keys)
        part = (f"**{s}:** chattering lifts {m['chatter']} modelled, {i['chatter']} ignored, {t['chatter']} with "
                f"tendons (of {m['points']}).")
        if i["chatter"] > m["chatter"]:
            part += " Modelling the resistance removes " + (
                "all of the ignored controller's chatter." if m["chatter"] == 0 else
                f"{i['chatter'] - m['chatter']} of the ignored controller's chattering lifts.")
        elif m["chatter"] > i["chatter"]:
            more = m["chatter"] - i["chatter"]
            part += (f" Here modelling does not help: {more} more lift{'s' if more != 1 else ''} "
                     f"chatter{'' if more != 1 else 's'} with the resistance modelled than ignored.")
        else:
            part += " Modelling the resistance does not change the number of chattering lifts on this grid."
        part += (f" Median IAE {fmt(m['median_iae'])} rad s modelled, {fmt(i['median_iae'])} ignored, "
                 f"{fmt(t['median_iae'])} with tendons")
        if m["median_iae"] < i["median_iae"]:
            part += f" (modelling lowers it by {100 * (1 - m['median_iae'] / i['median_iae']):.0f} %)"
        if m["median_iae"] > 1.5 * t["median_iae"]:
            part += (f": even modelled, the fixed-end bundle tracks {m['median_iae'] / t['median_iae']:.2g} times "
                     "worse than the tendon bundle (X27 counts the resistance of the active bundle's own vented "
                     "MUs, not of the vented antagonist bundle, whose push the PID has to work off)")
        part += "."
        part += (f" The fixed-end bundle is less efficient than the tendon bundle at {below_tendon} of {len(keys)} "
                 f"lifts even when modelled (median ratio {ratio:.3f}).")
        if worse_iae:
            part += f" At {worse_iae} of {len(keys)} lifts the modelled controller tracks worse (IAE) than the ignoring one."
        text.append(part)
    ms, ts = _stats(g["fixed_end_modelled"], "semu"), _stats(g["tendon"], "semu")
    if ms["points"] and ts["points"]:
        em, et = _grid(g["fixed_end_modelled"], "semu", "efficiency"), _grid(g["tendon"], "semu", "efficiency")
        identical = all(same(em[k], et[k]) for k in em if k in et and not math.isnan(em[k]))
        mi = _grid(g["fixed_end_ignored"], "semu", "efficiency")
        if all(same(em[k], mi[k]) for k in em if k in mi and not math.isnan(em[k])):
            text.append("SEMU has no vented MU in its active bundle, so the controller's resistance setting does not "
                        "change it (modelled and ignored give the same efficiencies).")
        text.append("SEMU (one N-fold MU per bundle) " +
                    ("gives the same efficiency with both mountings." if identical else
                     f"differs between the mountings (median efficiency {fmt(ms['median_eta'])} fixed end, "
                     f"{fmt(ts['median_eta'])} tendon)."))
    L += [t + "\n" for t in text]


def section(out_dir, figures):
    folder = os.path.join(out_dir, "resistive")
    data = load(folder)
    if data is None:
        return []
    meta = data["meta"]
    act = meta.get("actuator", {})
    res = act.get("resistive", {})
    L = ["## Resistive forces of compressed MUs: fixed-end and tendon bundles", ""]
    intro = ("An MU compressed past its free strain in a fixed-end bundle pushes back (X25, X26, docs/model.md "
             "section 17); tendon bundles have R = 0 (the study's model). Actuator: "
             f"`{os.path.basename(act.get('file', '?'))}`")
    if res:
        intro += (f", k_0 = {fmt(res['k0_N'])} N, k_1 = {fmt(res['k1_N_per_Pa'])} N/Pa, delta_c = "
                  f"{fmt(res['delta_c'])}, k_c = {fmt(res['kc_N'])} N")
    if "EXAMPLE" in act.get("name", "") + act.get("description", ""):
        intro += " (the file marks these as an EXAMPLE, not a measurement: fit yours with `famvr fit --compression`)"
    intro += (". The controller either models the resistance (X27, X28) or ignores it (`\"resistance\": "
              "\"ignored\"`).")
    L += [intro, ""]
    _force_strain_lines(data, L)
    if "resistive_force_strain.png" in figures:
        L += [f"![{figures['resistive_force_strain.png']}](figures/resistive_force_strain.png)", "",
              f"*{figures['resistive_force_strain.png']}*", ""]
    _table2_lines(data, L)
    _fig10_lines(data, L, act.get("l0_m"))
    if "resistive_fig10.png" in figures:
        L += [f"![{figures['resistive_fig10.png']}](figures/resistive_fig10.png)", "",
              f"*{figures['resistive_fig10.png']}*", ""]
    _fig11_lines(data, L)
    if "resistive_fig11.png" in figures:
        L += [f"![{figures['resistive_fig11.png']}](figures/resistive_fig11.png)", "",
              f"*{figures['resistive_fig11.png']}*", ""]
    return L
