"""famvr.sensitivity, control_map, force_strain, synthesize_characterization, merge, the simulate
and transition_map flags added with them, and defaults(): the CLI's run functions in-process,
compared with the famvr program on the same inputs."""

import inspect
import json
import os
import subprocess

import numpy as np
import pytest

import famvr
from conftest import cli_error, cli_json, run_cli, small_sweep_study, source, write_json


def text(path):
    with open(path, "rb") as f:
        return f.read()


def load(path):
    with open(path) as f:
        return json.load(f)


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_defaults_are_the_cli_structs():
    """Every keyword default of the Python calls is the C++ options struct's (the CLI's) default."""
    functions = ["actuator", "simulate", "sweep", "fit", "sensitivity", "control_map", "transition_map", "force_strain", "tune",
                 "tune_csf", "anti_chatter", "gsa", "robust_csf", "transition_risk", "plan_characterization",
                 "synthesize_characterization", "merge", "reproduce"]
    compared = 0
    for name in functions:
        cpp = famvr.defaults(name)
        for param in inspect.signature(getattr(famvr, name)).parameters.values():
            if param.default is inspect.Parameter.empty or param.default is None or param.name not in cpp:
                continue
            expected = cpp[param.name]
            value = list(param.default) if isinstance(param.default, tuple) else param.default
            assert value == expected, f"{name}({param.name}={param.default!r}): the CLI's default is {expected!r}"
            compared += 1
    assert compared >= 50
    assert famvr.defaults("transition_risk")["actuator"] == famvr.data_path("latex_fam.json")


def test_actuator_command_equals_cli():
    point = famvr.actuator(pressure_kPa=450, strain=0.12, units=2)
    assert point == cli_json("actuator", "--pressure-kPa", 450, "--strain", 0.12, "--units", 2)
    assert point["force_N"] == famvr.Actuator.load().force(450e3, 0.12)
    assert point["bundle_force_N"] == 2 * point["force_N"]
    inverse = famvr.actuator(invert_force_N=point["bundle_force_N"], strain=0.12, units=2)
    assert inverse == cli_json("actuator", "--invert-force-N", point["bundle_force_N"], "--strain", 0.12, "--units", 2)
    assert inverse["reachable"] and inverse["pressure_Pa"] == pytest.approx(450e3, rel=1e-9)
    with pytest.raises(famvr.InputError) as e:
        famvr.actuator(pressure_kPa=450)
    assert str(e.value) == cli_error("actuator", "--pressure-kPa", 450)


def test_sensitivity_point_and_grid_equal_cli(workdir):
    point = famvr.sensitivity(pressure_kPa=300, strain=0.15, units=2)
    cli = cli_json("sensitivity", "--pressure-kPa", 300, "--strain", 0.15, "--units", 2)
    assert without(point, "provenance") == without(cli, "provenance")
    # Three methods of one derivative agree (E33-E38).
    d = point["dF_dP"]
    assert d["analytic"] == pytest.approx(d["autodiff"], rel=1e-12)
    assert d["analytic"] == pytest.approx(d["finite_difference"], rel=1e-5)
    out = os.path.join(workdir, "cli")
    run_cli("sensitivity", "--grid", "--out", out, "--pressure-points", 4, "--strain-points", 5)
    g = famvr.sensitivity(grid=True, pressure_points=4, strain_points=5, frame=False)
    csv = famvr.read_csv(os.path.join(out, "sensitivity_grid.csv"), frame=False)
    for column, values in csv.items():
        np.testing.assert_array_equal(g["sensitivity_grid.csv"][column], values, err_msg=column)
    with pytest.raises(ValueError) as e:
        famvr.sensitivity(pressure_kPa=300)
    assert str(e.value) == cli_error("sensitivity", "--pressure-kPa", 300)


def test_control_map_and_force_strain_equal_cli(workdir):
    for name, flags, kwargs, files in (
            ("control-map", ["--points", 101, "--hysteresis", 0.1], dict(points=101, hysteresis=0.1),
             ["control_map.csv"]),
            ("force-strain", ["--strain-points", 11, "--c-sf", 1.05], dict(strain_points=11, c_SF=1.05),
             ["force_strain_states.csv", "force_strain_boundaries.csv"])):
        cli_out, py_out = os.path.join(workdir, name, "cli"), os.path.join(workdir, name, "py")
        run_cli(name, "--out", cli_out, *flags)
        getattr(famvr, name.replace("-", "_"))(out=py_out, frame=False, **kwargs)
        for f in files:
            assert text(os.path.join(py_out, f)) == text(os.path.join(cli_out, f)), f
    with pytest.raises(ValueError, match="hysteresis"):
        famvr.control_map(hysteresis=1.0)


def test_transition_map_hysteresis_equals_cli(workdir):
    out = os.path.join(workdir, "cli")
    run_cli("transition-map", "--out", out, "--hysteresis", 0.1)
    r = famvr.transition_map(hysteresis=0.1, out=os.path.join(workdir, "py"), frame=False)
    assert text(os.path.join(workdir, "py", "transition_map.csv")) == text(os.path.join(out, "transition_map.csv"))
    assert "falling" in set(r["transition_map.csv"]["branch"])


def test_synthesize_characterization_equals_cli(workdir):
    cli_file = os.path.join(workdir, "cli.csv")
    run_cli("synthesize-characterization", "--out", cli_file, "--seed", 9, "--repeats", 2, "--force-sigma-N", 1.5)
    py_file = os.path.join(workdir, "py.csv")
    data = famvr.synthesize_characterization(py_file, seed=9, repeats=2, force_sigma_N=1.5, frame=False)
    assert text(py_file) == text(cli_file)
    # 14 pressures x 2 repeats; noise about the actuator's own fit: the mean offset is small.
    assert len(data["pressure_kPa"]) == 28
    fam = famvr.Actuator.load()
    residual = data["blocked_force_N"] - fam.force(data["pressure_kPa"] * 1e3, 0.0)
    assert abs(residual.mean()) < 3 * 1.5 / np.sqrt(28) and 0.5 < residual.std() < 3.0
    with pytest.raises(famvr.InputError) as e:
        famvr.synthesize_characterization(actuator="/nonexistent/fam.json")
    assert str(e.value) == cli_error("synthesize-characterization", "--actuator", "/nonexistent/fam.json", "--out",
                                     os.path.join(workdir, "x.csv"))


def test_merge_equals_cli(workdir):
    study = write_json(os.path.join(workdir, "sweep.json"), small_sweep_study())
    shards = []
    for k in range(2):
        shards.append(os.path.join(workdir, f"shard{k}"))
        run_cli("sweep", "--study", study, "--out", shards[-1], "--shard", f"{k}/2", "--threads", 1)
    run_cli("merge", *shards, "--out", os.path.join(workdir, "cli"))
    r = famvr.merge(shards, os.path.join(workdir, "py"), frame=False)
    assert text(os.path.join(workdir, "py", "results.csv")) == text(os.path.join(workdir, "cli", "results.csv"))
    cli = load(os.path.join(workdir, "cli", "results.json"))
    assert without(r["results.json"], "provenance") == without(cli, "provenance")
    assert len(r["results.csv"]["efficiency"]) == 8
    with pytest.raises(famvr.InputError) as e:
        famvr.merge([shards[0]], shards[0])
    assert str(e.value) == cli_error("merge", shards[0], "--out", shards[0])
    with pytest.raises(TypeError):
        famvr.merge(shards[0], os.path.join(workdir, "z"))


def test_simulate_switching_and_air_flags_equal_cli(workdir):
    out = os.path.join(workdir, "cli")
    flags = dict(hysteresis=0.05, min_dwell_s=0.02, duration_s=0.5, hold_before_s=0.1, hold_after_s=0.1)
    run_cli("simulate", "--study", source("studies-data", "fig10.json"), "--run", "batch_csf", "--out", out,
            "--hysteresis", 0.05, "--min-dwell-s", 0.02, "--duration-s", 0.5, "--hold-before-s", 0.1,
            "--hold-after-s", 0.1)
    r = famvr.simulate(source("studies-data", "fig10.json"), run="batch_csf", **flags)
    cli = load(os.path.join(out, "summary.json"))["runs"][0]
    assert without(r["batch_csf"]["summary"], "csv", "wall_s") == without(cli, "csv", "wall_s")
    assert r["batch_csf"]["summary"]["controller"]["hysteresis"] == 0.05
    assert r["batch_csf"]["summary"]["controller"]["min_dwell_s"] == 0.02
    with pytest.raises(famvr.InputError) as e:
        famvr.simulate(source("studies-data", "fig10.json"), run="batch_csf", fluid="steam")
    assert str(e.value) == cli_error("simulate", "--study", source("studies-data", "fig10.json"), "--run", "batch_csf",
                                     "--out", os.path.join(workdir, "x"), "--fluid", "steam")


def test_reproduce_bad_input():
    with pytest.raises(ValueError, match="threads"):
        famvr.reproduce("/tmp/never", threads=-1)
    with pytest.raises(TypeError, match="out"):
        famvr.reproduce(3)


def test_reproduce_quick_equals_cli(workdir):
    cli_out, py_out = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("reproduce", "--quick", "--out", cli_out, "--threads", 1)
    summary = famvr.reproduce(py_out, quick=True, threads=2)
    manifest = load(os.path.join(cli_out, "manifest.json"))
    assert [p["name"] for p in summary["parts"]] == [p["name"] for p in manifest["parts"]]
    # The study's anchors (docs/model.md section 3), computed in-process: 371 N, 46.84 deg, 403.7 N.
    for anchor in summary["anchors"]:
        assert abs(anchor["relative_difference"]) < 1e-3, anchor
    py_manifest = load(os.path.join(py_out, "manifest.json"))
    assert py_manifest["files"] == manifest["files"]
    csv_files = [f for f in manifest["files"] if f.endswith(".csv")]
    assert len(csv_files) >= 20
    for f in csv_files:
        # Input files are recorded by path (the unequal-units variants' bundle files lie in the
        # output folder): the two folders' names are the only difference allowed.
        ours = text(os.path.join(py_out, f)).replace(py_out.encode(), cli_out.encode())
        assert ours == text(os.path.join(cli_out, f)), f


def test_a_run_leaving_the_physical_domain_is_the_clis_error(workdir):
    fig10 = source("studies-data", "fig10.json")
    with pytest.raises(ValueError) as e:
        famvr.simulate(fig10, run="batch_csf", M_ext_kg=50, duration_s=2)
    message = cli_error("simulate", "--study", fig10, "--run", "batch_csf", "--out", os.path.join(workdir, "o"),
                        "--m-ext-kg", 50, "--duration-s", 2)
    assert str(e.value) == message and "left the physical domain" in message


def test_plot_draws_a_gsa_folder_as_gsa_not_as_a_sweep(workdir):
    # A famvr gsa folder also holds results.csv / results.json (a sweep table's files): reports/plot.py
    # must take the gsa kind, whose figures REPORT.md links, not the generic sweep plot.
    pytest.importorskip("matplotlib")
    study, out = os.path.join(workdir, "ishigami.json"), os.path.join(workdir, "ishigami")
    with open(study, "w") as f:
        json.dump({"gsa": {"method": "sobol", "N": 64, "seed": 1, "model": "ishigami", "second_order": True}}, f)
    run_cli("gsa", "--study", study, "--out", out)
    subprocess.run(["/usr/bin/python3", source("reports", "plot.py"), out], check=True, capture_output=True)
    with open(os.path.join(out, "figures", "figures.json")) as f:
        figures = json.load(f)
    assert sorted(figures) == ["ishigami_convergence.png", "ishigami_indices.png", "ishigami_second_order.png"]
    for name in figures:
        assert os.path.getsize(os.path.join(out, "figures", name)) > 0
