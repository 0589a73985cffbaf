"""The Python front end as the CLI's twin: every flag a keyword with the same default (walking
the CLI's own --help, not a list kept here), no temporary folders, silent by default."""

import inspect
import math
import os
import re

import pytest

import famvr
from conftest import run_cli, source, write_json


def cli_commands():
    """The subcommands `famvr --help` lists."""
    _, out, _ = run_cli("--help")
    names = []
    in_subcommands = False
    for line in out.splitlines():
        if line.startswith("Subcommands:"):
            in_subcommands = True
            continue
        m = re.match(r"^  ([a-z][a-z-]*)\s", line)
        if in_subcommands and m:
            names.append(m.group(1))
    return names


def cli_flags(command):
    """(name, default text or None) of every option `famvr COMMAND --help` shows (positionals too)."""
    _, out, _ = run_cli(command, "--help")
    flags = []
    for line in out.splitlines():
        m = re.match(r"^  (--[A-Za-z0-9-]+|[A-Z]+|[a-z]+)( [A-Z,.]+(?: \.\.\.)?)?(=\S*)?( REQUIRED)?(\s|$)", line)
        if not m or m.group(1) in ("-h,--help", "--help"):
            continue
        if m.group(1).startswith("-") or m.group(2):
            flags.append((m.group(1), m.group(3)[1:] if m.group(3) else None))
    return flags


def snake(flag):
    return flag.lstrip("-").replace("-", "_").lower()


def same_default(cli_text, py_default):
    if cli_text is None:
        return py_default is None or py_default is False
    if isinstance(py_default, bool):
        return cli_text == str(py_default).lower()
    if isinstance(py_default, (int, float)):
        return math.isclose(float(cli_text), py_default, rel_tol=0, abs_tol=0)
    if isinstance(py_default, list):
        return [float(x) for x in cli_text.split(",")] == [float(x) for x in py_default]
    return cli_text == py_default


def test_every_cli_flag_is_a_keyword_with_the_same_default():
    names = cli_commands()
    assert len(names) >= 21
    python_name = {spec["name"]: py for py, spec in famvr.commands().items()}
    checked = 0
    for name in names:
        assert name in python_name, f"famvr {name} has no Python function"
        fn = getattr(famvr, python_name[name])
        parameters = {p.lower(): (p, v.default) for p, v in inspect.signature(fn).parameters.items()}
        flags = cli_flags(name)
        assert flags, name
        for flag, default in flags:
            key = snake(flag)
            assert key in parameters, f"famvr {name} {flag}: no keyword {key} of famvr.{python_name[name]}"
            keyword, py_default = parameters[key]
            if py_default is inspect.Parameter.empty:  # a required argument: no default on either side
                assert default is None, f"famvr {name} {flag}: CLI default {default!r}, Python none"
                continue
            assert same_default(default, py_default), f"famvr {name} {flag}: CLI {default!r}, Python {py_default!r}"
            assert famvr.defaults(python_name[name])[keyword] == py_default
            checked += 1
    assert checked >= 150


def test_rerun_plot_and_export_have_python_calls():
    for name in ("rerun", "plot", "export_mat"):
        assert callable(getattr(famvr, name))
        assert isinstance(famvr.defaults(name), dict)
    with pytest.raises(ValueError, match="no command 'nope'"):
        famvr.defaults("nope")


def test_no_temporary_folders_and_no_cli_includes():
    """python/ never makes a temporary folder; nothing outside studies/cli/ includes it."""
    for root, _, files in os.walk(source("python")):
        for name in files:
            if name.endswith((".py", ".cpp", ".h")):
                with open(os.path.join(root, name)) as f:
                    text = f.read()
                assert "tempfile" not in text and "mkdtemp" not in text, name
    for top in ("core", "fitting", "studies", "python", "bench", "fuzz"):
        for root, _, files in os.walk(source(top)):
            if os.path.abspath(root).startswith(source("studies", "cli")):
                continue
            for name in files:
                if name.endswith((".cpp", ".h")):
                    with open(os.path.join(root, name)) as f:
                        assert '#include "studies/cli/' not in f.read(), os.path.join(root, name)


def test_results_in_memory_equal_the_files(workdir):
    """control_map without out: the same bytes the CLI writes, parsed, and no folder made."""
    out = os.path.join(workdir, "cli")
    run_cli("control-map", "--out", out, "--points", 11)
    before = set(os.listdir(workdir))
    r = famvr.control_map(points=11, frame=False)
    assert set(os.listdir(workdir)) == before
    cli = famvr.read_csv(os.path.join(out, "control_map.csv"), frame=False)
    assert list(r["control_map.csv"]) == list(cli)
    for column in cli:
        assert list(r["control_map.csv"][column]) == list(cli[column]), column


def test_simulate_is_silent_unless_asked(capfd):
    lift = {"actuator": source("data", "latex_fam.json"), "arm": source("data", "arm.json"), "scheme": "batch",
            "controller": {"scenario": "corrected", "c_SF": 1.0},
            "trajectory": {"theta_start_deg": 0, "theta_end_deg": 20, "duration_s": 0.2, "hold_before_s": 0,
                           "hold_after_s": 0}}
    famvr.simulate(lift)
    assert capfd.readouterr().err == ""
    famvr.simulate(lift, progress=True)
    assert "famvr: simulate:" in capfd.readouterr().err


def test_type_and_value_errors_name_the_keyword():
    with pytest.raises(TypeError, match="control_map: points must be an integer"):
        famvr.control_map(points="many")
    with pytest.raises(famvr.InputError, match="control_map: points must be >= 2"):
        famvr.control_map(points=1)
    with pytest.raises(famvr.InputError, match="control_map: c_SF must be finite"):
        famvr.control_map(c_SF=float("nan"))
    with pytest.raises(TypeError, match="control_map: c_SF must be a number, a str"):
        famvr.control_map(c_SF=1j)
    with pytest.raises(famvr.InputError, match="control_map: units must be at most"):
        famvr.control_map(units=2 ** 63)
    with pytest.raises(TypeError, match="unexpected keyword argument 'pointz'"):
        famvr.control_map(pointz=3)


def test_every_command_is_silent_unless_asked(capfd):
    """A command's report lines (here synthesize-characterization's "wrote ...") reach stderr only
    with progress=True; warnings become Python warnings."""
    famvr.synthesize_characterization(seed=3, repeats=1)
    assert capfd.readouterr().err == ""
    famvr.synthesize_characterization(seed=3, repeats=1, progress=True)
    assert "famvr synthesize-characterization:" in capfd.readouterr().err


def test_a_python_call_records_the_command_line_that_repeats_it(workdir):
    """famvr rerun repeats a folder a Python call wrote (its provenance holds the equivalent
    famvr command line), from Python and from the CLI."""
    out = os.path.join(workdir, "cm")
    r = famvr.transition_map(strain=0.12, c_SF=1.05, out=out, frame=False)
    line = r["transition_map.json"]["provenance"]["command_line"]
    assert line[:2] == ["famvr", "transition-map"] and line[line.index("--c-sf") + 1] == "1.05"
    assert famvr.rerun(out)["matches"] is True
    assert run_cli("rerun", out)[0] == 0


def test_plot_refuses_a_folder_it_cannot_read(workdir):
    """famvr plot on a corrupt summary.json, a truncated CSV or a `figures` that is a file: one line
    "famvr: error: plot: <file>: ..." and exit 2, never a Python traceback."""
    pytest.importorskip("matplotlib")
    import shutil
    import subprocess

    from conftest import FAMVR_BINARY

    def plot(folder):
        env = dict(os.environ, FAMVR_REPORTS_DIR=source("reports"), MPLBACKEND="Agg")
        p = subprocess.run([FAMVR_BINARY, "plot", folder], capture_output=True, text=True, env=env, timeout=300)
        return p.returncode, p.stderr

    cm = os.path.join(workdir, "cm")
    run_cli("control-map", "--points", 5, "--out", cm)
    with open(os.path.join(cm, "control_map.csv")) as f:
        table = f.read()
    truncated = os.path.join(workdir, "truncated")
    os.makedirs(truncated)
    shutil.copy(os.path.join(cm, "control_map.json"), truncated)
    with open(os.path.join(truncated, "control_map.csv"), "w") as f:
        f.write(table[: len(table) // 2].rsplit(",", 1)[0])  # cut in the middle of a record
    code, err = plot(truncated)
    assert code == 2 and "Traceback" not in err, err
    assert "famvr: error: plot: " + os.path.join(truncated, "control_map.csv") + ": record" in err, err

    sim = os.path.join(workdir, "sim")
    run_cli("simulate", "--study", source("studies-data", "fig10.json"), "--run", "orderly_csf", "--out", sim,
            "--duration-s", 0.2, "--hold-before-s", 0.05, "--hold-after-s", 0.05)
    with open(os.path.join(sim, "summary.json"), "w") as f:
        f.write('{"runs": [')
    code, err = plot(sim)
    assert code == 2 and "Traceback" not in err, err
    assert "summary.json: invalid JSON" in err, err

    with open(os.path.join(cm, "figures"), "w") as f:
        f.write("not a folder")
    code, err = plot(cm)
    assert code == 2 and "Traceback" not in err, err
    assert "figures: is a file" in err, err
