"""famvr.fit, transition_map, tune, tune_csf and read: the CLI's run functions, the CLI's files."""

import json
import os

import numpy as np
import pytest

import famvr
from conftest import cli_error, run_cli, source, write_json


def load(path):
    with open(path) as f:
        return json.load(f)


def drop_provenance(py, cli):
    """The CLI records its command line and file paths, a Python call its own: the provenance blocks
    agree on the build, and everything else must be equal."""
    p, c = py.pop("provenance"), cli.pop("provenance")
    assert p["famvr_version"] == c["famvr_version"] and p["git_commit"] == c["git_commit"]
    assert sorted(p["files"]) == sorted(c["files"])


def test_transition_map_equals_cli(workdir):
    out = os.path.join(workdir, "cli")
    run_cli("transition-map", "--out", out, "--strain", 0.12, "--c-sf", 1.05)
    r = famvr.transition_map(strain=0.12, c_SF=1.05, frame=False)
    cli = load(os.path.join(out, "transition_map.json"))
    py = r["transition_map.json"]
    py["actuator"].pop("file"), cli["actuator"].pop("file")
    drop_provenance(py, cli)
    assert py == cli
    assert len(py["rows"]) == 16
    assert list(r["transition_map.csv"]["scheme"]) == [row["scheme"] for row in cli["rows"]]


def test_fit_equals_cli(workdir):
    data = source("data", "latex_characterization.csv")
    out = os.path.join(workdir, "cli", "fit.json")
    run_cli("fit", "--data", data, "--actuator", source("data", "latex_fam.json"), "--out", out)
    r = famvr.fit(data, actuator=source("data", "latex_fam.json"), frame=False)
    assert r["fit"]["blocked_force"] == load(out)["blocked_force"]
    assert r["fit"]["free_strain"] == load(out)["free_strain"]
    curves = famvr.read_csv(os.path.join(workdir, "cli", "fit.curves.csv"), frame=False)
    for name, column in curves.items():
        np.testing.assert_array_equal(r["curves"][name], column, err_msg=name)
    # A fitted actuator is an actuator: the 600 kPa blocked force close to the file's fit.
    fitted = famvr.Actuator.from_dict(r["fit"])
    assert fitted.force(600e3, 0.0) == pytest.approx(famvr.Actuator.load().force(600e3, 0.0), rel=0.02)
    with pytest.raises(famvr.InputError) as e:
        famvr.fit("/nonexistent/data.csv")
    assert str(e.value) == cli_error("fit", "--data", "/nonexistent/data.csv", "--out", os.path.join(workdir, "x.json"))


def small_tuning(kind):
    study = {
        "actuator": source("data", "latex_fam.json"), "arm": source("data", "arm.json"), "scheme": "batch",
        "controller": {"scenario": "under_eps", "c_SF": 1.0},
        "trajectory": {"theta_start_deg": 0, "theta_end_deg": 42, "duration_s": 1.0, "hold_before_s": 0.1,
                       "hold_after_s": 0.2},
    }
    set_ = {"grid": [{"field": "scheme", "values": ["batch", "orderly"]}]}
    if kind == "tune":
        study["tune"] = {"variables": [{"name": "c_SF", "lower": 1.0, "upper": 1.3}], "max_evaluations": 6,
                         "starts": 1, "training": set_, "test": {"points": [{"trajectory.duration_s": 1.5}]}}
    else:
        study["tune_csf"] = {"s_eps": [0.9, 1.0], "c_SF_lower": 1.0, "c_SF_upper": 1.3, "tolerance": 0.05,
                             "trajectories": set_}
    return study


@pytest.mark.parametrize("kind", ["tune", "tune_csf"])
def test_tuning_equals_cli(workdir, kind):
    study_file = write_json(os.path.join(workdir, kind + ".json"), small_tuning(kind))
    out = os.path.join(workdir, "cli")
    run_cli(kind.replace("_", "-"), "--study", study_file, "--out", out, "--threads", 1)
    r = getattr(famvr, kind)(study_file, threads=2, frame=False)
    name = "tune.json" if kind == "tune" else "csf_curve.json"
    cli, py = load(os.path.join(out, name)), r[name]
    for key in ("threads", "wall_s"):
        cli.pop(key), py.pop(key)
    drop_provenance(py, cli)
    assert py == cli
    csv_name = "history.csv" if kind == "tune" else "csf_curve.csv"
    cli_csv = famvr.read_csv(os.path.join(out, csv_name), frame=False)
    for column, values in cli_csv.items():
        np.testing.assert_array_equal(r[csv_name][column], values)
    # The same study as a dict gives the same result.
    again = getattr(famvr, kind)(small_tuning(kind), threads=1, frame=False)
    again[name].pop("threads"), again[name].pop("wall_s"), again[name].pop("study")
    again[name].pop("provenance")
    py.pop("study")
    assert again[name] == py


def test_read_any_output_folder(workdir):
    out = os.path.join(workdir, "sim")
    run_cli("simulate", "--study", source("studies-data", "fig10.json"), "--run", "batch_csf", "--out", out,
            "--duration-s", 0.5, "--hold-before-s", 0.1, "--hold-after-s", 0.1, "--every", 5)
    r = famvr.read(out, frame=False)
    assert sorted(r) == ["batch_csf.csv", "summary.json"]
    assert r["summary.json"] == load(os.path.join(out, "summary.json"))
    with open(os.path.join(out, "batch_csf.csv")) as f:
        header = f.readline().strip().split(",")
        first = [float(x) for x in f.readline().strip().split(",")]
    assert list(r["batch_csf.csv"]) == header
    assert [r["batch_csf.csv"][h][0] for h in header] == first
    with pytest.raises(famvr.InputError, match="not a folder"):
        famvr.read(os.path.join(workdir, "missing"))
