"""famvr.simulate: the run function of famvr simulate, results in memory, against the CLI."""

import json
import os
import threading
import time

import numpy as np
import pytest

import famvr
from conftest import cli_error, run_cli, source

FIG10 = source("studies-data", "fig10.json")
SHORT = {"duration_s": 1.5, "hold_before_s": 0.2, "hold_after_s": 0.3}
FLAGS = ["--duration-s", "1.5", "--hold-before-s", "0.2", "--hold-after-s", "0.3"]


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [list(map(float, line.split(","))) for line in f]
    return header, np.array(rows)


@pytest.fixture(scope="module")
def cli_runs():
    # One CLI run of two Figure 10 runs (shortened), every sample, into a fresh folder.
    import shutil
    import tempfile
    out = tempfile.mkdtemp(prefix=f"famvr_py_{os.getpid()}_sim_")
    try:
        for run in ("batch_under_eps", "orderly_csf"):
            run_cli("simulate", "--study", FIG10, "--run", run, "--out", os.path.join(out, run), *FLAGS)
        runs = {}
        for run in ("batch_under_eps", "orderly_csf"):
            with open(os.path.join(out, run, "summary.json")) as f:
                summary = json.load(f)["runs"][0]
            runs[run] = (summary, read_csv(os.path.join(out, run, run + ".csv")))
        yield runs
    finally:
        shutil.rmtree(out, ignore_errors=True)


@pytest.mark.parametrize("run", ["batch_under_eps", "orderly_csf"])
def test_same_results_as_cli_bit_for_bit(cli_runs, run):
    summary, (header, table) = cli_runs[run]
    result = famvr.simulate(FIG10, run=run, **SHORT)
    assert list(result) == [run]
    s = result[run]["summary"]
    for key in ("efficiency", "IAE_rad_s", "W_out_J", "E_in_J", "max_abs_error_deg", "switches", "reversals",
                "chatter", "transitions", "steps", "final_theta_deg", "max_units_plus"):
        assert s[key] == summary[key], key
    trace = result[run]["trace"]
    assert list(trace) == header
    for c, name in enumerate(header):
        assert trace[name].dtype == np.float64
        np.testing.assert_array_equal(trace[name], table[:, c], err_msg=name)


def test_chatter_run_has_transitions(cli_runs):
    # batch_under_eps chatters at the transitions (Figure 10): the test must see switches.
    s = famvr.simulate(FIG10, run="batch_under_eps", **SHORT)["batch_under_eps"]["summary"]
    assert len(s["transitions"]) > 0 and s["switches"]["plus"] > 0


def test_every_and_all_runs():
    all_runs = famvr.simulate(FIG10, every=10, duration_s=0.5, hold_before_s=0.1, hold_after_s=0.1)
    with open(FIG10) as f:
        text = "".join(line for line in f if not line.lstrip().startswith("//"))
    names = [r["name"] for r in json.loads(text)["runs"]]
    assert list(all_runs) == names
    full = famvr.simulate(FIG10, run=names[0], duration_s=0.5, hold_before_s=0.1, hold_after_s=0.1)
    np.testing.assert_array_equal(all_runs[names[0]]["trace"]["theta_deg"], full[names[0]]["trace"]["theta_deg"][::10])


def test_dict_study_and_out_folder(workdir):
    with open(FIG10) as f:
        study = json.loads("".join(line for line in f if not line.lstrip().startswith("//")))
    study["actuator"] = source("data", "latex_fam.json")
    study["arm"] = source("data", "arm.json")
    from_dict = famvr.simulate(study, run="batch_csf", out=workdir, **SHORT)
    from_file = famvr.simulate(FIG10, run="batch_csf", **SHORT)
    assert from_dict["batch_csf"]["summary"]["IAE_rad_s"] == from_file["batch_csf"]["summary"]["IAE_rad_s"]
    # With out, the CLI's files: the CSV holds the trace.
    header, table = read_csv(os.path.join(workdir, "batch_csf.csv"))
    np.testing.assert_array_equal(table[:, header.index("F_tot_N")], from_dict["batch_csf"]["trace"]["F_tot_N"])
    assert os.path.exists(os.path.join(workdir, "summary.json"))


def test_no_files_without_out(workdir):
    cwd = os.getcwd()
    os.chdir(workdir)
    try:
        famvr.simulate(FIG10, run="batch_csf", duration_s=0.3, hold_before_s=0.1, hold_after_s=0.1)
        assert os.listdir(workdir) == []
    finally:
        os.chdir(cwd)


def test_errors():
    with pytest.raises(TypeError, match="unexpected keyword argument 'kp'"):
        famvr.simulate(FIG10, kp=3)
    with pytest.raises(ValueError, match="simulate: c_SF must be > 0"):
        famvr.simulate(FIG10, c_SF=-1.0)
    with pytest.raises(TypeError, match="simulate: duration_s must be a number"):
        famvr.simulate(FIG10, duration_s="long")
    with pytest.raises(TypeError, match="simulate: study"):
        famvr.simulate(42)
    with pytest.raises(famvr.InputError) as e:
        famvr.simulate(FIG10, run="nope")
    assert str(e.value) == cli_error("simulate", "--study", FIG10, "--run", "nope", "--out", "/nonexistent/x")
    with pytest.raises(famvr.InputError) as e:
        famvr.simulate(FIG10, scheme="random")
    assert str(e.value) == cli_error("simulate", "--study", FIG10, "--scheme", "random", "--out", "/nonexistent/x")


def test_gil_released_during_a_run():
    # A pure-Python thread that never sleeps: it can run while simulate is in C++ only if
    # simulate released the GIL (with the GIL held, it would wait for simulate to return).
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())

    t = threading.Thread(target=ticker)
    t.start()
    try:
        start = time.perf_counter()
        famvr.simulate(FIG10, every=100)  # six 22.5 s runs
        end = time.perf_counter()
    finally:
        done.set()
        t.join()
    inside = [x for x in ticks if start < x < end]
    assert len(inside) > 0
