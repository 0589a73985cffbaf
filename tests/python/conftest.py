"""Shared fixtures of the famvr Python tests (run by ctest: tests/python/CMakeLists.txt sets
PYTHONPATH to the build folder's module, FAMVR_BINARY and FAMVR_SOURCE_DIR)."""

import json
import os
import shutil
import subprocess
import tempfile

import pytest

SOURCE_DIR = os.environ.get("FAMVR_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
FAMVR_BINARY = os.environ.get("FAMVR_BINARY", os.path.join(SOURCE_DIR, "build", "famvr"))


def source(*parts):
    return os.path.join(SOURCE_DIR, *parts)


@pytest.fixture
def workdir():
    """A fresh folder unique to this process and test, removed afterwards."""
    path = tempfile.mkdtemp(prefix=f"famvr_py_{os.getpid()}_")
    try:
        yield path
    finally:
        shutil.rmtree(path, ignore_errors=True)


def run_cli(*args, check=True):
    """Runs the famvr program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([FAMVR_BINARY, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"famvr {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    return json.loads(run_cli(*args)[1])


def cli_error(*args):
    """The message the CLI prints after 'famvr: error: ' (it must exit 2)."""
    code, _, err = run_cli(*args, check=False)
    assert code == 2, err
    line = [l for l in err.splitlines() if l.startswith("famvr: error: ")][0]
    return line[len("famvr: error: "):]


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)
    return path


def small_sweep_study():
    """A 2 x 2 x 2 subset of studies-data/fig11.json (short lifts), as a dict."""
    return {
        "name": "small_sweep",
        "actuator": source("data", "latex_fam.json"),
        "arm": source("data", "arm.json"),
        "scheme": "batch",
        "controller": {"scenario": "corrected", "c_SF": 1.1, "Ts_s": 0.001, "substeps": 1},
        "trajectory": {"range_deg": 30, "center_deg": 0, "duration_s": 1, "hold_before_s": 0.2, "hold_after_s": 0.3},
        "space": {"grid": [
            {"field": "trajectory.duration_s", "from": 0.1, "to": 1.0, "count": 2, "spacing": "log"},
            {"field": "trajectory.range_deg", "from": 10, "to": 40, "count": 2},
            {"field": "scheme", "values": ["batch", "semu"]},
        ]},
    }
