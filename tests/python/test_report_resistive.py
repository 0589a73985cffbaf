"""reports/report_resistive.py (issue 30): the REPORT.md section's sentences follow the numbers of the
files, not fixed text. Hand-made folders in famvr's format: the same Figure 10 / Figure 11 files with
the roles of the variants swapped must change the words."""

import csv
import json
import os
import sys

sys.path.insert(0, os.path.join(os.environ.get("FAMVR_SOURCE_DIR", "."), "reports"))
import report_resistive  # noqa: E402


def run(name, scheme, eta, e_in, iae, switches, chatter, bulge=None):
    r = {"name": f"{scheme}_{name}", "scheme": scheme, "efficiency": eta, "E_in_J": e_in, "W_out_J": 3.0,
         "IAE_rad_s": iae, "switches": {"plus": switches, "minus": 0}, "chatter": chatter, "csv": "x.csv"}
    if bulge is not None:
        r["resistive"] = {"resistance": name.split("_")[-1], "max_bulge_mm": bulge}
    return r


def write_folder(root, modelled_chatters):
    d = os.path.join(root, "resistive")
    os.makedirs(os.path.join(d, "fig10"))
    with open(os.path.join(d, "resistive.json"), "w") as f:
        json.dump({"actuator": {"file": "a.json", "name": "EXAMPLE", "l0_m": 0.16,
                                "resistive": {"k0_N": 200, "k1_N_per_Pa": 2e-4, "delta_c": 0.04, "kc_N": 50}}}, f)
    good, bad = (406, True), (2, False)
    m, i = (good, bad) if modelled_chatters else (bad, good)
    runs = []
    for scheme in ("batch", "orderly"):
        runs += [run("fixed_end_modelled", scheme, 0.28, 11.8, 0.08 if m[1] else 4e-4, *m, bulge=47.0),
                 run("fixed_end_ignored", scheme, 0.27, 11.6, 0.08 if i[1] else 4e-4, *i, bulge=47.0),
                 run("tendon", scheme, 0.30, 10.9, 4e-4, 2, False)]
    with open(os.path.join(d, "fig10", "summary.json"), "w") as f:
        json.dump({"runs": runs}, f)
    header = ["trajectory.duration_s", "trajectory.range_deg", "scheme", "efficiency", "IAE_rad_s", "chatter"]
    for variant in report_resistive.VARIANTS:
        os.makedirs(os.path.join(d, "fig11", variant))
        rows = []
        for k, duration in enumerate((0.1, 1.0, 10.0)):
            for scheme in ("batch", "orderly", "semu"):
                chat = scheme != "semu" and k == 0 and (variant == "fixed_end_modelled") == modelled_chatters \
                    and variant != "tendon"
                eta = {"tendon": 0.21}.get(variant, 0.20)
                rows.append([duration, 20, scheme, eta, 0.05 if variant != "tendon" else 0.01, int(chat)])
        cols = header + ([] if variant == "tendon" else ["max_bulge_mm"])
        with open(os.path.join(d, "fig11", variant, "results.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for r in rows:
                w.writerow(r + ([] if variant == "tendon" else [30.0]))
    return root


def text(root):
    return "\n".join(report_resistive.section(root, {}))


def test_words_follow_which_variant_chatters(tmp_path):
    ignored_chatters = text(write_folder(str(tmp_path / "a"), modelled_chatters=False))
    modelled_chatters = text(write_folder(str(tmp_path / "b"), modelled_chatters=True))
    # Figure 10: the chattering run is named by its numbers.
    assert "modelled, 2 switches (as with tendons), no chatter; ignored, 406 switches, chatter" in ignored_chatters
    assert "modelled, 406 switches (tendons 2), chatter; ignored, 2 switches, no chatter" in modelled_chatters
    # Figure 11: which controller removes chatter follows the counts.
    assert "Modelling the resistance removes all of the ignored controller's chatter." in ignored_chatters
    assert "Here modelling does not help: 1 more lift chatters" in modelled_chatters
    assert "removes all" not in modelled_chatters
    # The energy cost is stated from E_in (modelled 11.8 J against the tendon's 10.9 J): in both.
    for t in (ignored_chatters, modelled_chatters):
        assert "E_in 11.8 J against 10.9 J with tendons (+8.3 %" in t
        assert "SEMU has no vented MU in its active bundle" in t


def test_no_folder_no_section(tmp_path):
    assert report_resistive.section(str(tmp_path), {}) == []
