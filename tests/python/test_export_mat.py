"""famvr export --mat: the MAT-file read back with scipy.io.loadmat equals the CSV and JSON files
(read here with the csv and json modules, independently of famvr)."""

import csv
import json
import math
import os

import numpy as np
import pytest
import scipy.io

from conftest import cli_json, run_cli, small_sweep_study, source, write_json


def csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def same_json(mat, value, path):
    """The loadmat(simplify_cells=True) value `mat` holds the JSON `value`."""
    if isinstance(value, dict):
        assert isinstance(mat, dict), path
        return
    if isinstance(value, bool):
        assert bool(mat) == value, path
    elif value is None:
        assert math.isnan(mat), path
    elif isinstance(value, (int, float)):
        assert float(mat) == float(value), path
    elif isinstance(value, str):
        assert mat == value, path
    elif isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                   for v in value):
        np.testing.assert_array_equal(np.atleast_1d(mat).astype(float), np.array(value, dtype=float), err_msg=path)


@pytest.fixture(scope="module")
def exported():
    import shutil
    import tempfile
    root = tempfile.mkdtemp(prefix=f"famvr_py_{os.getpid()}_mat_")
    try:
        folder = os.path.join(root, "out")
        run_cli("simulate", "--study", source("studies-data", "fig10.json"), "--run", "orderly_csf", "--out",
                os.path.join(folder, "fig10"), "--duration-s", 0.5, "--hold-before-s", 0.1, "--hold-after-s", 0.1,
                "--every", 7)
        study = write_json(os.path.join(root, "small.json"), small_sweep_study())
        run_cli("sweep", "--study", study, "--out", os.path.join(folder, "sweep"), "--threads", 2)
        run_cli("transition-map", "--out", os.path.join(folder, "tm"))
        mat = os.path.join(root, "all.mat")
        printed = cli_json("export", "--mat", mat, folder)
        yield folder, mat, printed
    finally:
        shutil.rmtree(root, ignore_errors=True)


def test_every_file_is_one_struct(exported):
    folder, mat, printed = exported
    files = sorted(printed["files"])
    assert files == ["fig10/orderly_csf.csv", "fig10/summary.json", "sweep/results.csv", "sweep/results.json",
                     "tm/transition_map.csv", "tm/transition_map.json"]
    m = scipy.io.loadmat(mat, simplify_cells=True)
    names = m["famvr_names"]
    for f, v in zip(printed["files"], printed["variables"]):
        assert v in m, v
        assert names[v]["file"] == f
    assert printed["variables"][printed["files"].index("fig10/summary.json")] == "fig10_summary"
    assert printed["variables"][printed["files"].index("sweep/results.csv")] == "sweep_results_csv"


def test_csv_columns_equal(exported):
    folder, mat, printed = exported
    m = scipy.io.loadmat(mat, simplify_cells=True)
    for f, v in zip(printed["files"], printed["variables"]):
        if not f.endswith(".csv"):
            continue
        header, rows = csv_columns(os.path.join(folder, f))
        original = list(m["famvr_names"][v]["original"])
        matlab = list(m["famvr_names"][v]["matlab"])
        assert original == header
        for c, name in enumerate(header):
            field = matlab[c]
            assert field.isidentifier() and len(field) <= 63 and field[0].isalpha()
            values = np.atleast_1d(m[v][field])
            texts = [row[c] for row in rows]
            numbers = [number(t) for t in texts if t != ""]
            if all(n is not None for n in numbers) and numbers:
                expected = np.array([math.nan if t == "" else float(t) for t in texts])
                np.testing.assert_array_equal(values.astype(float), expected, err_msg=f"{f}:{name}")
            else:
                assert [str(x) for x in values] == texts, f"{f}:{name}"
    # Units stay in the names; dotted paths become identifiers, the original kept.
    sweep = m["famvr_names"]["sweep_results_csv"]
    assert "trajectory_duration_s" in list(sweep["matlab"])
    assert "trajectory.duration_s" in list(sweep["original"])
    assert "IAE_rad_s" in m["sweep_results_csv"]
    assert "P_plus_1_kPa" in m["fig10_orderly_csf"]


def test_json_values_equal(exported):
    folder, mat, printed = exported
    m = scipy.io.loadmat(mat, simplify_cells=True)
    with open(os.path.join(folder, "fig10", "summary.json")) as f:
        summary = json.load(f)
    s = m["fig10_summary"]
    run = summary["runs"][0]
    r = s["runs"]  # one run: a 1 x 1 cell, simplified to the struct
    r = r[0] if isinstance(r, (list, np.ndarray)) else r
    for key, value in run.items():
        same_json(r[key], value, "runs{1}." + key)
    same_json(s["every"], summary["every"], "every")
    with open(os.path.join(folder, "tm", "transition_map.json")) as f:
        tm = json.load(f)
    rows = m["tm_transition_map_json"]["rows"]
    assert len(rows) == len(tm["rows"]) == 16
    for got, want in zip(rows, tm["rows"]):
        for key in ("scheme", "scenario", "discontinuity_type", "direction", "onset_force_N"):
            same_json(got[key], want[key], "rows." + key)


def test_errors(exported):
    folder, mat, _ = exported
    code, _, err = run_cli("export", "--mat", mat + ".x", "/nonexistent/folder", check=False)
    assert code == 2 and "famvr: error:" in err
    empty = os.path.join(os.path.dirname(mat), "empty")
    os.makedirs(empty, exist_ok=True)
    code, _, err = run_cli("export", "--mat", mat + ".y", empty, check=False)
    assert code == 2 and "no .csv or .json file" in err
    assert not os.path.exists(mat + ".y")


def test_non_ascii_text_reads_back_in_scipy(workdir):
    """The one MAT string writer: any UTF-8 text (Latin, CJK, beyond the BMP) is a char array of its
    characters (miUTF8) that scipy.io.loadmat reads as the same text (bytes as uint8 chars were not)."""
    folder = os.path.join(workdir, "utf8")
    os.makedirs(folder)
    texts = ["é", "naïve ✓", "弾性", "𝄞 clef", "plain"]
    write_json(os.path.join(folder, "summary.json"), {"name": texts[0], "labels": texts, "é_field": 1.5})
    with open(os.path.join(folder, "table.csv"), "w", encoding="utf-8", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["label", "force_N"])
        for i, t in enumerate(texts):
            writer.writerow([t, i])
    mat = os.path.join(workdir, "utf8.mat")
    run_cli("export", "--mat", mat, folder)
    m = scipy.io.loadmat(mat, simplify_cells=True)
    assert m["summary"]["name"] == "é"
    assert list(m["summary"]["labels"]) == texts
    assert list(m["table"]["label"]) == texts
    np.testing.assert_array_equal(m["table"]["force_N"], np.arange(len(texts), dtype=float))
    # The original (non-identifier) field name is kept, readable, in famvr_names.
    assert "é_field" in list(m["famvr_names"]["summary"]["original"])
