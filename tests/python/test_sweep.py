"""famvr.sweep: the run function of famvr sweep, the table in memory, against results.csv."""

import csv
import os

import numpy as np
import pytest

import famvr
from conftest import cli_error, run_cli, small_sweep_study, write_json


def read_results_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture
def study_file(workdir):
    return write_json(os.path.join(workdir, "small.json"), small_sweep_study())


def test_equals_cli_results_csv(workdir, study_file):
    out = os.path.join(workdir, "cli")
    run_cli("sweep", "--study", study_file, "--out", out, "--threads", 2)
    header, rows = read_results_csv(os.path.join(out, "results.csv"))
    table = famvr.sweep(study_file, threads=2, frame=False)
    assert list(table) == header
    assert len(rows) == 8
    for c, name in enumerate(header):
        column = table[name]
        assert len(column) == len(rows)
        for r, row in enumerate(rows):
            if name == "scheme":
                assert column[r] == row[c]
            else:
                # results.csv prints the shortest round-trip text: the same double.
                assert float(column[r]) == float(row[c]) or (np.isnan(float(row[c])) and np.isnan(column[r])), name
    assert table["efficiency"].dtype == np.float64
    assert table["switches_plus"].dtype == np.int64
    assert table["chatter"].dtype == np.bool_
    assert (table["steps"] > 0).all()


def test_thread_count_does_not_change_the_table(study_file):
    one = famvr.sweep(study_file, threads=1, frame=False, progress=False)
    two = famvr.sweep(study_file, threads=2, frame=False, progress=False)
    for name in one:
        np.testing.assert_array_equal(one[name], two[name])


def test_dict_study_and_files_identical_to_cli(workdir, study_file):
    out_cli, out_py = os.path.join(workdir, "cli"), os.path.join(workdir, "py")
    run_cli("sweep", "--study", study_file, "--out", out_cli, "--threads", 1)
    famvr.sweep(study_file, threads=2, out=out_py, frame=False)
    with open(os.path.join(out_cli, "results.csv"), "rb") as a, open(os.path.join(out_py, "results.csv"), "rb") as b:
        assert a.read() == b.read()
    from_dict = famvr.sweep(small_sweep_study(), frame=False, progress=False)
    from_file = famvr.sweep(study_file, frame=False, progress=False)
    np.testing.assert_array_equal(from_dict["IAE_rad_s"], from_file["IAE_rad_s"])
    assert not os.path.exists(os.path.join(os.getcwd(), "results.csv"))


def test_dataframe_when_pandas_is_there(study_file):
    pandas = pytest.importorskip("pandas")
    df = famvr.sweep(study_file, progress=False)
    assert isinstance(df, pandas.DataFrame) and len(df) == 8
    np.testing.assert_array_equal(df["IAE_rad_s"].to_numpy(), famvr.sweep(study_file, frame=False)["IAE_rad_s"])


def test_errors(workdir, study_file):
    bad = small_sweep_study()
    bad["space"]["grid"][0]["field"] = "trajectory.nonsense"
    bad_file = write_json(os.path.join(workdir, "bad.json"), bad)
    with pytest.raises(famvr.InputError) as e:
        famvr.sweep(bad_file)
    assert str(e.value) == cli_error("sweep", "--study", bad_file, "--out", os.path.join(workdir, "never"))
    with pytest.raises(famvr.InputError, match="sweep: threads must be >= 0 and <= 4096, got -1"):
        famvr.sweep(study_file, threads=-1)
    with pytest.raises(TypeError, match="sweep: threads must be an integer"):
        famvr.sweep(study_file, threads="2")
    with pytest.raises(ValueError, match="resume needs --out"):
        famvr.sweep(study_file, resume=True)
