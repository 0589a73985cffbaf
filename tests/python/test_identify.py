"""famvr.identify (docs/model.md section 18): the run function of famvr identify in memory, against
the CLI on the same recording: the same identified.json numbers and the residual / validation series
as numpy arrays equal to the CLI's CSV columns."""

import json
import os

import numpy as np
import pytest

import famvr
from conftest import cli_error, run_cli, source

TRUTH = source("studies-data", "identify_truth.json")
NOMINAL = source("studies-data", "identify_nominal.json")
ESTIMATE = "arm.M_ext_kg,s_eps"


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = np.array([list(map(float, line.split(","))) for line in f])
    return {name: rows[:, i] for i, name in enumerate(header)}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """Two short synthetic recordings of the true plant (the README example's, 250 Hz) and the CLI's identify."""
    d = tmp_path_factory.mktemp("identify")
    for run, seed in (("lift", 1), ("heldout", 2)):
        run_cli("simulate", "--study", TRUTH, "--run", run, "--out", d / f"truth_{run}", "--every", "50",
                "--record", d / f"{run}.csv", "--sample-rate-hz", "250", "--sigma-theta-deg", "0.02",
                "--sigma-p-pa", "500", "--seed", seed)
    run_cli("identify", "--study", NOMINAL, "--recording", d / "lift.csv", "--validate", d / "heldout.csv",
            "--estimate", ESTIMATE, "--out", d / "cli")
    with open(d / "cli" / "identified.json") as f:
        cli = json.load(f)
    return d, cli


def test_python_returns_the_cli_numbers_and_series_as_arrays(recorded):
    d, cli = recorded
    out = famvr.identify(NOMINAL, recording=str(d / "lift.csv"), estimate=ESTIMATE, validate=str(d / "heldout.csv"),
                         frame=False)
    result = out["identified.json"]
    for name in ("arm.M_ext_kg", "s_eps"):
        for key in ("value", "std_error", "low", "high", "std_error_white_noise"):
            assert result["parameters"][name][key] == pytest.approx(cli["parameters"][name][key], rel=1e-12)
    assert result["validation"]["fit_percent"] == pytest.approx(cli["validation"]["fit_percent"], rel=1e-12)
    assert result["warnings"] == cli["warnings"]
    # The truth (0.32 kg, 0.93) inside 3.29 standard errors (99.9 %) and the held-out fit >= 90 %.
    for name, true in (("arm.M_ext_kg", 0.32), ("s_eps", 0.93)):
        p = result["parameters"][name]
        assert abs(p["value"] - true) < 3.29 * p["std_error"], (name, p)
    assert result["validation"]["fit_percent"] >= 90.0
    for csv_name, columns in (("residuals.csv", ("t_s", "theta_measured_deg", "theta_model_deg", "residual_deg")),
                              ("validation.csv", ("t_s", "theta_measured_deg", "theta_model_deg"))):
        table = out[csv_name]
        expected = read_csv(d / "cli" / csv_name)
        for c in columns:
            assert isinstance(table[c], np.ndarray) and table[c].dtype == np.float64
            np.testing.assert_allclose(table[c], expected[c], rtol=1e-12, atol=1e-12)
    # residual = model - measured, sample by sample.
    r = out["residuals.csv"]
    np.testing.assert_allclose(r["residual_deg"], r["theta_model_deg"] - r["theta_measured_deg"], atol=1e-12)


def test_an_unknown_parameter_name_is_an_input_error(recorded):
    d, _ = recorded
    with pytest.raises(famvr.InputError, match="arm.mass"):
        famvr.identify(NOMINAL, recording=str(d / "lift.csv"), estimate="arm.mass")
    message = cli_error("identify", "--study", NOMINAL, "--recording", os.path.join(d, "lift.csv"),
                        "--estimate", "arm.mass", "--out", os.path.join(d, "bad"))
    assert "arm.mass" in message
