"""famvr.transition_risk, robust_csf, plan_characterization, gsa and anti_chatter: the CLI's run
functions called in-process, compared with the famvr program on the same small inputs (the files
byte for byte where they are deterministic), bad input as the CLI's message, and physics checks."""

import json
import os

import numpy as np
import pytest

import famvr
from conftest import cli_error, run_cli, source, write_json

# Fields that record how a run was made, not what it computed.
RUN_FIELDS = ("wall_s", "threads", "provenance")


def load(path):
    with open(path) as f:
        return json.load(f)


def text(path):
    with open(path, "rb") as f:
        return f.read()


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def same_files(cli_dir, py_dir, names):
    for name in names:
        assert text(os.path.join(py_dir, name)) == text(os.path.join(cli_dir, name)), name


@pytest.fixture(scope="module")
def fit_file(tmp_path_factory):
    """famvr fit of the project's synthetic characterization data (with covariance)."""
    path = str(tmp_path_factory.mktemp("fit") / "fit.json")
    famvr.fit(source("data", "latex_characterization.csv"), actuator=source("data", "latex_fam.json"), out=path,
              frame=False)
    return path


def scaled_fit(fit_file, folder, scale):
    """The fit with its covariances times scale^2 (coefficient noise times scale)."""
    fit = load(fit_file)
    for part in ("blocked_force", "free_strain"):
        fit[part]["covariance"] = [[c * scale * scale for c in row] for row in fit[part]["covariance"]]
    return write_json(os.path.join(folder, f"fit_x{scale:g}.json"), fit)


# --- transition-risk --------------------------------------------------------------------------

def test_transition_risk_equals_cli(workdir, fit_file):
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("transition-risk", "--fit", fit_file, "--out", cli_out, "--draws", 300, "--strain-points", 5,
            "--c-sf", "1,1.05", "--seed", 7, "--threads", 1)
    r = famvr.transition_risk(fit_file, draws=300, strain_points=5, c_SF=[1.0, 1.05], seed=7, threads=2,
                              out=py_out, frame=False)
    same_files(cli_out, py_out, ["transition_risk.csv"])
    cli = load(os.path.join(cli_out, "transition_risk.json"))
    assert without(r["transition_risk.json"], *RUN_FIELDS) == without(cli, *RUN_FIELDS)
    rows = r["transition_risk.csv"]
    assert len(rows["p_jump_up"]) == 2 * 2 * 2 * 5  # c_SF x scheme x transition x strain
    # Without out: the same table from a temporary folder.
    again = famvr.transition_risk(fit_file, draws=300, strain_points=5, c_SF=[1.0, 1.05], seed=7, frame=False)
    for column, values in rows.items():
        np.testing.assert_array_equal(again["transition_risk.csv"][column], values, err_msg=column)


def test_transition_risk_probabilities_and_noise(workdir, fit_file):
    # Probabilities of a partition of the draws: each in [0, 1], the four sum to 1, and the
    # Wilson interval holds the estimate.
    r = famvr.transition_risk(fit_file, draws=400, strain_points=6, c_SF=[1.0, 1.03], seed=11, frame=False)
    t = r["transition_risk.csv"]
    parts = np.stack([t["p_jump_up"], t["p_jump_down"], t["p_dwell"], t["p_none"]])
    assert ((parts >= 0) & (parts <= 1)).all()
    np.testing.assert_allclose(parts.sum(axis=0), 1.0, atol=1e-12)
    assert (t["p_jump_up_low"] <= t["p_jump_up"]).all() and (t["p_jump_up"] <= t["p_jump_up_high"]).all()
    # More coefficient noise (the draws' z scaled): where the nominal fit is clearly safe (no jump up
    # with the covariance / 1e4), a jump up needs a deviation beyond a margin, so its probability
    # grows with the noise (non-decreasing per row up to a binomial standard error at 400 draws,
    # increasing in total).
    rows = []
    for scale in (0.01, 0.5, 1.0, 2.0, 4.0):
        f = scaled_fit(fit_file, workdir, scale)
        rows.append(famvr.transition_risk(f, draws=400, strain_points=6, c_SF=[1.0, 1.03], seed=11,
                                          frame=False)["transition_risk.csv"]["p_jump_up"])
    rows = np.array(rows)  # scale x row
    safe = rows[0] == 0.0
    assert safe.sum() >= 10
    assert (np.diff(rows[:, safe], axis=0) >= -0.025).all(), rows[:, safe]
    totals = rows[:, safe].sum(axis=1)
    assert (np.diff(totals) > 0).all(), totals
    assert rows[-1, safe].max() > 0.1


def test_transition_risk_bad_input(workdir, fit_file):
    with pytest.raises(ValueError) as e:
        famvr.transition_risk(fit_file, draws=0)
    message = cli_error("transition-risk", "--fit", fit_file, "--out", os.path.join(workdir, "x"), "--draws", 0)
    assert str(e.value) == message and "--draws" in message
    with pytest.raises(famvr.InputError) as e:
        famvr.transition_risk(fit_file, units=1)
    assert str(e.value) == cli_error("transition-risk", "--fit", fit_file, "--out", os.path.join(workdir, "x"),
                                     "--units", 1)
    with pytest.raises(TypeError, match="draws"):
        famvr.transition_risk(fit_file, draws="many")


# --- robust-csf -------------------------------------------------------------------------------

def small_robust_study():
    return {
        "name": "small_robust",
        "actuator": source("data", "latex_fam.json"), "arm": source("data", "arm.json"), "scheme": "batch",
        "controller": {"scenario": "corrected", "c_SF": 1.0},
        "trajectory": {"theta_start_deg": 0, "theta_end_deg": 42, "duration_s": 1, "hold_before_s": 0.2,
                       "hold_after_s": 0.3},
        "robust_csf": {"draws": 8, "seed": 3, "c_SF": {"from": 1.0, "to": 1.1, "count": 3}, "tolerance": 0.02,
                       "trajectories": {"grid": [{"field": "scheme", "values": ["batch", "orderly"]}]}},
    }


def test_robust_csf_equals_cli(workdir, fit_file):
    study = write_json(os.path.join(workdir, "robust.json"), small_robust_study())
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("robust-csf", "--study", study, "--fit", fit_file, "--out", cli_out, "--threads", 1)
    r = famvr.robust_csf(study, fit=fit_file, threads=2, out=py_out, frame=False)
    same_files(cli_out, py_out, ["chatter_vs_csf.csv", "chatter_by_trajectory.csv", "runs/results.csv"])
    cli = load(os.path.join(cli_out, "robust_csf.json"))
    assert without(r["robust_csf.json"], *RUN_FIELDS) == without(cli, *RUN_FIELDS)
    curve = r["chatter_vs_csf.csv"]
    assert (curve["draws"] == 8).all() and (curve["pairs"] == 16).all()  # X17: 8 draws (x 2 trajectories)
    assert (curve["p_chatter"] <= curve["p_upper_cp"]).all()
    assert ((curve["p_low"] <= curve["p_chatter"]) & (curve["p_chatter"] <= curve["p_high"])).all()
    assert ((curve["p_low"] >= 0) & (curve["p_high"] <= 1)).all()
    # The study as a dict (paths from the current folder) gives the same curve.
    again = famvr.robust_csf(small_robust_study(), fit=fit_file, frame=False)
    for column, values in curve.items():
        np.testing.assert_array_equal(again["chatter_vs_csf.csv"][column], values, err_msg=column)


def test_robust_csf_bad_input(workdir, fit_file):
    study = write_json(os.path.join(workdir, "robust.json"), small_robust_study())
    with pytest.raises(ValueError) as e:
        famvr.robust_csf(study, fit=fit_file, alpha=1.5)
    message = cli_error("robust-csf", "--study", study, "--fit", fit_file, "--out", os.path.join(workdir, "x"),
                        "--alpha", 1.5)
    assert str(e.value) == message and "--alpha" in message
    bad = small_robust_study()
    bad["robust_csf"]["draws"] = 0
    bad_file = write_json(os.path.join(workdir, "bad.json"), bad)
    with pytest.raises(famvr.InputError) as e:
        famvr.robust_csf(bad_file, fit=fit_file)
    message = cli_error("robust-csf", "--study", bad_file, "--fit", fit_file, "--out", os.path.join(workdir, "x"))
    assert str(e.value) == message and "robust_csf.draws" in message


# --- plan-characterization --------------------------------------------------------------------

PLAN = dict(points=[6, 10], noise_scales=[1.0, 3.0], draws=150, c_SF_from=1.0, c_SF_to=1.15, c_SF_count=4, seed=5)


def plan_flags():
    return ["--points", "6,10", "--noise-scales", "1,3", "--draws", 150, "--c-sf-from", 1.0, "--c-sf-to", 1.15,
            "--c-sf-count", 4, "--seed", 5]


def test_plan_characterization_equals_cli(workdir):
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("plan-characterization", "--out", cli_out, "--threads", 1, *plan_flags())
    r = famvr.plan_characterization(out=py_out, threads=2, frame=False, **PLAN)
    same_files(cli_out, py_out, ["plan.csv", "plan_risk.csv", "plan_calibration.csv"])
    cli = load(os.path.join(cli_out, "plan.json"))
    assert without(r["plan.json"], *RUN_FIELDS) == without(cli, *RUN_FIELDS)
    plan = r["plan.csv"]
    assert len(plan["points"]) == 4  # 2 point counts x 2 noise levels
    risk = r["plan_risk.csv"]
    assert ((risk["p_jump_up_lift"] >= 0) & (risk["p_jump_up_lift"] <= risk["p_jump_up_lift_high"]) &
            (risk["p_jump_up_lift_high"] <= 1)).all()
    # The fitted curves' error grows with the noise of the data.
    for n in (6, 10):
        low = plan["rmse_force_N"][(plan["points"] == n) & (plan["noise_scale"] == 1.0)][0]
        high = plan["rmse_force_N"][(plan["points"] == n) & (plan["noise_scale"] == 3.0)][0]
        assert high > low


def test_plan_characterization_bad_input(workdir):
    for kwargs, flags, field in ((dict(alpha=1.5), ["--alpha", 1.5], "--alpha"),
                                 (dict(c_SF_from=1.2, c_SF_to=1.1), ["--c-sf-from", 1.2, "--c-sf-to", 1.1],
                                  "--c-sf-to")):
        with pytest.raises(ValueError) as e:
            famvr.plan_characterization(**kwargs)
        message = cli_error("plan-characterization", "--out", os.path.join(workdir, "x"), *flags)
        assert str(e.value) == message and field in message
    with pytest.raises(ValueError, match="force_order"):
        famvr.plan_characterization(force_order=9)


# --- gsa --------------------------------------------------------------------------------------

ISHIGAMI_S1 = [0.3139, 0.4424, 0.0]
ISHIGAMI_ST = [0.5576, 0.4424, 0.2437]


def test_gsa_equals_cli(workdir):
    study = write_json(os.path.join(workdir, "ishigami.json"), {"gsa": {"N": 256, "seed": 4, "model": "ishigami"}})
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("gsa", "--study", study, "--out", cli_out, "--threads", 1)
    r = famvr.gsa(study, threads=2, out=py_out, frame=False)
    same_files(cli_out, py_out, ["design.csv", "results.csv", "indices.csv", "convergence.csv", "study.json"])
    cli = load(os.path.join(cli_out, "indices.json"))
    assert without(r["indices.json"], *RUN_FIELDS) == without(cli, *RUN_FIELDS)
    # --analyze of the CLI's folder (written elsewhere) gives the same indices.
    again = famvr.gsa(analyze=cli_out, out=os.path.join(workdir, "analyzed"), frame=False)
    assert text(os.path.join(workdir, "analyzed", "indices.csv")) == text(os.path.join(cli_out, "indices.csv"))
    assert list(again["indices.csv"]["factor"]) == list(r["indices.csv"]["factor"])
    # design_only: the design and the study, nothing run.
    d = famvr.gsa(study, design_only=True, frame=False)
    assert sorted(d) == ["design.csv", "study.json"]
    for column, values in famvr.read_csv(os.path.join(cli_out, "design.csv"), frame=False).items():
        np.testing.assert_array_equal(d["design.csv"][column], values, err_msg=column)


def test_gsa_ishigami_closed_form(workdir):
    study = write_json(os.path.join(workdir, "ishigami.json"), {"gsa": {"N": 4096, "seed": 1, "model": "ishigami"}})
    r = famvr.gsa(study, frame=False)
    indices = r["indices.csv"]
    assert len(indices["S1"]) == 3
    np.testing.assert_allclose(indices["S1"], ISHIGAMI_S1, atol=0.05)
    np.testing.assert_allclose(indices["ST"], ISHIGAMI_ST, atol=0.05)
    assert (indices["S1_low"] <= indices["S1_high"]).all() and (indices["ST_low"] <= indices["ST_high"]).all()


def test_gsa_bad_input(workdir):
    study = write_json(os.path.join(workdir, "bad.json"), {"gsa": {"N": 1000, "seed": 1, "model": "ishigami"}})
    with pytest.raises(famvr.InputError) as e:
        famvr.gsa(study)
    message = cli_error("gsa", "--study", study, "--out", os.path.join(workdir, "x"))
    assert str(e.value) == message and '"gsa.N"' in message
    with pytest.raises(ValueError) as e:
        famvr.gsa()
    assert str(e.value) == cli_error("gsa", "--out", os.path.join(workdir, "x"))


# --- anti-chatter -----------------------------------------------------------------------------

def small_anti_chatter_study():
    return {
        "name": "small_anti_chatter",
        "actuator": source("data", "latex_fam.json"), "arm": source("data", "arm.json"), "scheme": "batch",
        "controller": {"scenario": "corrected", "c_SF": 1.0},
        "trajectory": {"theta_start_deg": 0, "theta_end_deg": 36, "duration_s": 2, "hold_before_s": 0.2,
                       "hold_after_s": 0.3},
        "anti_chatter": {
            "s_eps": [0.9], "schemes": ["batch", "orderly"],
            "rules": [{"name": "c_SF", "variable": "c_SF", "lower": 1.0, "upper": 1.4, "tolerance": 0.02},
                      {"name": "hysteresis", "variable": "hysteresis", "lower": 0.0, "upper": 0.6,
                       "tolerance": 0.02}],
            "design_set": {"points": [{"trajectory.duration_s": 2}]},
            "evaluation_set": {"points": [{"trajectory.duration_s": 2}, {"trajectory.duration_s": 1}]},
            "evaluation_labels": ["design", "faster"],
        },
    }


def test_anti_chatter_equals_cli(workdir):
    study = write_json(os.path.join(workdir, "ac.json"), small_anti_chatter_study())
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("anti-chatter", "--study", study, "--out", cli_out, "--threads", 1)
    r = famvr.anti_chatter(study, threads=2, out=py_out, frame=False)
    same_files(cli_out, py_out, ["design_curves.csv", "anti_chatter.csv"])
    cli = load(os.path.join(cli_out, "anti_chatter.json"))
    assert without(r["anti_chatter.json"], *RUN_FIELDS) == without(cli, *RUN_FIELDS)
    # At each rule's design value the design trajectory does not chatter (the bisection's promise).
    rows = r["anti_chatter.csv"]
    found = (rows["chatter_free_in_range"] == 1) & (rows["trajectory"] == "design")
    assert found.any()
    assert (rows["chatter"][found] == 0).all()
    # The study as a dict: the same table.
    again = famvr.anti_chatter(small_anti_chatter_study(), frame=False)
    for column, values in r["design_curves.csv"].items():
        np.testing.assert_array_equal(again["design_curves.csv"][column], values, err_msg=column)


def test_anti_chatter_bad_input(workdir):
    study = small_anti_chatter_study()
    study["anti_chatter"]["rules"][0]["upper"] = 0.5
    path = write_json(os.path.join(workdir, "bad.json"), study)
    with pytest.raises(famvr.InputError) as e:
        famvr.anti_chatter(path)
    message = cli_error("anti-chatter", "--study", path, "--out", os.path.join(workdir, "x"))
    assert str(e.value) == message and "anti_chatter.rules[c_SF]" in message
