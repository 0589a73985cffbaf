"""REPORT.md section "Identification" (issue 31; docs/model.md section 18), from the files of
`famvr reproduce` in OUT/identification/: truth.json (the true plant's values, read by famvr from
studies-data/identify_truth.json), identified.json (the estimate, its intervals, the held-out
prediction), residuals.csv and validation.csv (drawn by reports/plot_identify.py). Called by report.py:

    report_identify.section(out_dir, figures) -> list of markdown lines

Standard library only; every number is read from famvr's output.
"""

import os

from _common import fmt, markdown_table, read_json

UNITS = {"arm.M_ext_kg": "kg", "arm.b_damping_N_s_per_m": "N s/m", "s_eps": "-", "theta_offset_deg": "deg"}


def section(out_dir, figures):
    folder = os.path.join(out_dir, "identification")
    if not os.path.exists(os.path.join(folder, "identified.json")) or not os.path.exists(
            os.path.join(folder, "truth.json")):
        return []
    result = read_json(os.path.join(folder, "identified.json"))
    truth = read_json(os.path.join(folder, "truth.json"))["truth"]
    lines = ["## Identification", ""]
    lines.append(
        "famvr's plant held against a recorded lift (docs/model.md section 18). The recording is synthetic: "
        "`famvr simulate --record` of `studies-data/identify_truth.json`, a plant with another load, damping and "
        "free strain than the nominal `studies-data/identify_nominal.json` (first-order valves; 500 Hz, 0.02 deg "
        "angle and 500 Pa pressure noise). The measured pressures drive the nominal arm and actuator; multiple "
        f"shooting (X31, {result['segments']} segments of {fmt(result['segment_s'], 3)} s, {result['samples']} "
        f"samples) estimates the unknowns. Intervals: value +- 1.96 standard errors of the covariance of the "
        "angle noise plus the measured pressures' noise propagated through the replay (sigma_P "
        f"{fmt(result['sigma_P_propagated_Pa'], 3)} Pa, the recording's own estimate); the angle noise's "
        "part alone (white) beside it: the pressures' noise drives the replay and dominates.")
    lines.append("")
    rows = []
    for name, p in result["parameters"].items():
        true = truth.get(name)
        inside = "" if true is None else ("yes" if p["low"] <= true <= p["high"] else "**no**")
        error = "" if true is None else f"{100.0 * (p['value'] - true) / true:+.2f} %"
        rows.append([f"`{name}` [{UNITS.get(name, '')}]", fmt(true) if true is not None else "", fmt(p["value"], 5),
                     f"[{fmt(p['low'], 5)}, {fmt(p['high'], 5)}]", fmt(p["std_error"], 3),
                     fmt(p["std_error_white_noise"], 3), error, inside])
    lines += markdown_table(["unknown", "truth", "estimate", "95 % interval", "std error",
                             "std error (white)", "error", "truth inside"], rows)
    lines.append("")
    lines.append(f"Residual RMS {fmt(result['residual_rms_deg'], 3)} deg (sigma_theta estimate "
                 f"{fmt(result['sigma_theta_estimate_deg'], 3)} deg), {result['iterations']} iterations, "
                 f"converged: {'yes' if result['converged'] else 'no'}; pressure floor "
                 f"{fmt(result['pressure_floor_Pa'], 4)} Pa.")
    warnings = result.get("warnings", [])
    lines.append("Identifiability warnings: " + ("none." if not warnings else "; ".join(warnings)))
    lines.append("")
    if "validation" in result:
        v = result["validation"]
        lines.append(f"Held-out recording (`heldout` run, {v['samples']} samples), predicted by single shooting "
                     f"with the identified values: RMSE {fmt(v['rmse_deg'], 3)} deg, NRMSE fit "
                     f"{fmt(v['fit_percent'], 4)} % (MATLAB `compare`'s measure).")
        lines.append("")
    for name in ("identify_fit.png", "identify_validation.png"):
        if name in figures:
            lines += [f"![{name}](figures/{name})", "", f"*{figures[name]}*", ""]
    return lines
