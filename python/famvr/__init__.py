"""famvr from Python: the FAM actuator model and famvr's studies, numpy in and out.

famvr is a C++ engine for variable-recruitment fluidic artificial muscle (FAM) bundles. This
package calls the same run functions as the ``famvr`` program (one implementation): the same
study files, the same validation and messages, the same numbers bit for bit.

    import famvr
    fam = famvr.Actuator.load("data/latex_fam.json")
    fam.force(600e3, 0.15)                              # N, at P = 600 kPa, eps = 0.15
    runs = famvr.simulate("studies/fig10.json", run="batch_csf")
    runs["batch_csf"]["summary"]["efficiency"], runs["batch_csf"]["trace"]["theta_deg"]
    table = famvr.sweep("studies/fig11.json", threads=2)   # columns (DataFrame with pandas)

Units are SI for the actuator (Pa, m, N, m^3); the study commands take the CLI's options
(``psys_kPa`` as ``--psys-kPa``) and return the CLI's columns, units in their names.

Errors: bad input raises :class:`InputError` (a ``ValueError``) with the CLI's message (the
text after ``famvr: error:``); a wrong type raises ``TypeError`` and a bad value or shape
``ValueError``, each naming the argument. Long runs release the GIL and use OpenMP threads.
"""

import csv as _csv
import io as _io
import json as _json
import math as _math
import os as _os
import shutil as _shutil
import tempfile as _tempfile

import numpy as _np

from . import _famvr
from ._famvr import InputError

__version__ = _famvr.__version__

__all__ = ["Actuator", "InputError", "simulate", "sweep", "fit", "transition_map", "tune", "tune_csf", "read",
           "export_mat", "data_path"]

InputError.__doc__ = "Bad input (a file, field or option): the message famvr's CLI prints after 'famvr: error:'."


def data_path(file_name):
    """Path of a file in famvr's data/ folder (e.g. ``data_path("latex_fam.json")``)."""
    return _famvr.data_path(_text("data_path", "file_name", file_name))


# ---------------------------------------------------------------------------------------------
# Argument checks: the argument's name in every message.

def _text(fn, name, value):
    if isinstance(value, _os.PathLike):
        value = _os.fspath(value)
    if not isinstance(value, str):
        raise TypeError(f"{fn}: {name} must be a str (or path), got {type(value).__name__}")
    return value


def _integer(fn, name, value, lo=None):
    if isinstance(value, bool) or not isinstance(value, (int, _np.integer)):
        raise TypeError(f"{fn}: {name} must be an int, got {type(value).__name__}")
    if lo is not None and value < lo:
        raise ValueError(f"{fn}: {name} must be >= {lo}, got {value}")
    return int(value)


def _number(fn, name, value, lo=None, lo_open=False):
    if isinstance(value, bool) or not isinstance(value, (int, float, _np.integer, _np.floating)):
        raise TypeError(f"{fn}: {name} must be a number, got {type(value).__name__}")
    value = float(value)
    if not _math.isfinite(value):
        raise ValueError(f"{fn}: {name} must be finite, got {value}")
    if lo is not None and (value <= lo if lo_open else value < lo):
        raise ValueError(f"{fn}: {name} must be {'>' if lo_open else '>='} {lo}, got {value}")
    return value


def _threads(fn, threads):
    return 0 if threads is None else _integer(fn, "threads", threads, lo=1)


def _array(fn, name, value, lo=None, hi=None, lo_open=False, hi_open=False, unit=""):
    """float64 array of `value`; TypeError for non-numbers, ValueError for non-finite or out-of-range values."""
    if value is None or isinstance(value, (str, bytes, dict)):
        raise TypeError(f"{fn}: {name} must be a number or an array of numbers, got {type(value).__name__}")
    try:
        a = _np.asarray(value, dtype=_np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{fn}: {name} must be a number or an array of numbers, got {type(value).__name__}") from None
    bad = ~_np.isfinite(a)
    if lo is not None:
        bad |= (a <= lo) if lo_open else (a < lo)
    if hi is not None:
        bad |= (a >= hi) if hi_open else (a > hi)
    if bad.any():
        index = tuple(int(i) for i in _np.argwhere(bad)[0])
        where = f"{name}[{', '.join(map(str, index))}]" if a.ndim else name
        rule = "finite"
        if lo is not None:
            rule += f", {'>' if lo_open else '>='} {lo:g}{unit}"
        if hi is not None:
            rule += f", {'<' if hi_open else '<='} {hi:g}{unit}"
        raise ValueError(f"{fn}: {name} must be {rule}; {where} = {a[index] if a.ndim else float(a)}")
    return a


def _broadcast(fn, named):
    """Flat inputs (each of the broadcast size, or of size 1) and the result shape."""
    try:
        shape = _np.broadcast_shapes(*(a.shape for _, a in named))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in named)
        raise ValueError(f"{fn}: the shapes of {shapes} do not broadcast") from None
    flat = []
    for _, a in named:
        if a.size == 1:
            flat.append(_np.ascontiguousarray(a.reshape(1)))
        else:
            flat.append(_np.ascontiguousarray(_np.broadcast_to(a, shape)).reshape(-1))
    return flat, shape


def _shaped(result, shape):
    result = result.reshape(shape)
    return result[()] if shape == () else result


# ---------------------------------------------------------------------------------------------

class Actuator:
    """One FAM: Table 1 geometry and the fits F_fit(P), eps_fit(P) (docs/model.md sections 2-4).

    Every method takes numbers or numpy arrays (broadcast against each other, numpy rules) and
    returns float64 (a numpy scalar for scalar inputs). SI units: pressures in Pa, strains
    eps = (l0 - l) / l0 (> 0 is contraction), forces in N, volumes in m^3.
    """

    def __init__(self, _impl):
        if not isinstance(_impl, _famvr.Actuator):
            raise TypeError("Actuator: use Actuator.load(path) or Actuator.from_dict(d)")
        self._impl = _impl

    @classmethod
    def load(cls, path=None):
        """Reads an actuator file (JSON, as data/latex_fam.json; default: that file)."""
        path = data_path("latex_fam.json") if path is None else _text("Actuator.load", "path", path)
        return cls(_famvr.Actuator.load(path))

    @classmethod
    def from_dict(cls, d, name="<dict>"):
        """An actuator from a dict with the fields of an actuator file (validated as the file is)."""
        if not isinstance(d, dict):
            raise TypeError(f"Actuator.from_dict: d must be a dict, got {type(d).__name__}")
        try:
            text = _json.dumps(d, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"Actuator.from_dict: d is not JSON data ({e})") from None
        return cls(_famvr.Actuator.from_json(text, _text("Actuator.from_dict", "name", name)))

    def to_dict(self):
        """The actuator's fields, as in its file."""
        return _json.loads(self._impl.to_json())

    @property
    def name(self):
        return self._impl.name

    @property
    def pressure_max_Pa(self):
        """Highest pressure of the fits' valid range [Pa]."""
        return self._impl.pressure_max_Pa

    @property
    def pressure_min_Pa(self):
        return self._impl.pressure_min_Pa

    def __repr__(self):
        return f"famvr.Actuator({self.name!r}, fits valid to {self.pressure_max_Pa / 1e3:g} kPa)"

    def force(self, P, eps):
        """Force F(P, eps) [N] of one FAM: E15 with the buckling rule E26 (0 for eps >= eps_fit(P)
        or P = 0) and the extension rule (kappa_eps = 1 for eps < 0). P [Pa] >= 0, -1 < eps < 1."""
        P = _array("force", "P", P, lo=0.0, unit=" Pa")
        eps = _array("force", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        (p, e), shape = _broadcast("force", [("P", P), ("eps", eps)])
        return _shaped(self._impl.force(p, e, int(_np.prod(shape))), shape)

    def free_strain(self, P):
        """Free strain eps_fit(P) (the fit of docs/model.md section 3), P [Pa] >= 0."""
        P = _array("free_strain", "P", P, lo=0.0, unit=" Pa")
        (p,), shape = _broadcast("free_strain", [("P", P)])
        return _shaped(self._impl.free_strain(p, int(_np.prod(shape))), shape)

    def threshold_pressure(self, eps, p_max=None):
        """P_th(eps) [Pa]: the smallest P in [0, p_max] with eps_fit(P) > eps (0 for eps <= 0),
        +inf when even eps_fit(p_max) <= eps (E26). p_max [Pa] defaults to the fits' range."""
        eps = _array("threshold_pressure", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        p_max = self.pressure_max_Pa if p_max is None else _number("threshold_pressure", "p_max", p_max, 0.0, True)
        (e,), shape = _broadcast("threshold_pressure", [("eps", eps)])
        return _shaped(self._impl.threshold_pressure(e, p_max, int(_np.prod(shape))), shape)

    def volume(self, eps):
        """FAM volume V(eps) [m^3] (E7), -1 < eps < 1."""
        eps = _array("volume", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        (e,), shape = _broadcast("volume", [("eps", eps)])
        return _shaped(self._impl.volume(e, int(_np.prod(shape))), shape)

    def invert(self, F, eps, p_sys, units=1, return_reachable=False):
        """The smallest pressure P [Pa] in [P_th(eps), p_sys] with units * F(P, eps) = F [N]
        (docs/model.md section 6): 0 for F <= 0, p_sys where even p_sys falls short. With
        return_reachable, also the boolean array "reachable below p_sys" (as famvr actuator
        --invert-force-N prints). p_sys [Pa] within the fits' range; units >= 1."""
        F = _array("invert", "F", F)
        eps = _array("invert", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        p_sys = _array("invert", "p_sys", p_sys, lo=0.0, lo_open=True, hi=self.pressure_max_Pa, unit=" Pa")
        units = _integer("invert", "units", units, lo=1)
        (f, e, s), shape = _broadcast("invert", [("F", F), ("eps", eps), ("p_sys", p_sys)])
        pressure, reachable = self._impl.invert(f, e, s, units, int(_np.prod(shape)))
        pressure = _shaped(pressure, shape)
        return (pressure, _shaped(reachable, shape)) if return_reachable else pressure


# ---------------------------------------------------------------------------------------------
# Studies: a path to a study file, or a dict (relative actuator / arm paths from the current folder).

def _study(fn, study):
    if isinstance(study, dict):
        try:
            text = _json.dumps(study, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{fn}: study is not JSON data ({e})") from None
        return str(study.get("name", "study")) if isinstance(study.get("name"), str) else "study", text
    return _text(fn, "study", study), None


_SIMULATE_OVERRIDES = {
    # name: (type, lower bound, open)  -- the flags of famvr simulate, with the same checks.
    "scheme": (str, None, False), "scenario": (str, None, False),
    "c_SF": (float, 0.0, True), "s_F": (float, 0.0, True), "s_eps": (float, 0.0, True),
    "KP": (float, 0.0, False), "KI": (float, 0.0, False), "KD": (float, 0.0, False),
    "Ts_s": (float, 0.0, True), "substeps": (int, 1, False), "units": (int, 1, False),
    "M_ext_kg": (float, 0.0, False), "psys_kPa": (float, 0.0, True), "duration_s": (float, 0.0, True),
    "theta_start_deg": (float, None, False), "theta_end_deg": (float, None, False),
    "range_deg": (float, None, False), "center_deg": (float, None, False),
    "hold_before_s": (float, 0.0, False), "hold_after_s": (float, 0.0, False),
}


def simulate(study, *, run=None, every=1, out=None, **overrides):
    """Closed-loop simulations of a study (famvr simulate; docs/model.md sections 5-7, 10).

    study: a study file path or a dict. run: only the run of that name. every: keep every K-th
    sample. out: also write DIR/NAME.csv and DIR/summary.json as famvr simulate does (no files
    otherwise). overrides: the fields famvr simulate's flags set in every run: scheme, scenario,
    c_SF, s_F, s_eps, KP, KI, KD, Ts_s, substeps, units, M_ext_kg, psys_kPa, duration_s,
    theta_start_deg, theta_end_deg, range_deg, center_deg, hold_before_s, hold_after_s.

    Returns {run name: {"summary": dict (as in summary.json: efficiency, IAE_rad_s, W_out_J,
    E_in_J, switches, chatter, transitions, ...), "trace": {column: float64 array}}} with the
    CSV's columns t_s, theta_des_deg, theta_deg, F_tot_N, n_plus, n_minus, P_plus_1_kPa, ...,
    P_minus_N_kPa, in run order.
    """
    label, text = _study("simulate", study)
    every = _integer("simulate", "every", every, lo=1)
    run = "" if run is None else _text("simulate", "run", run)
    out = "" if out is None else _text("simulate", "out", out)
    checked = {}
    for key, value in overrides.items():
        if key not in _SIMULATE_OVERRIDES:
            raise TypeError(f"simulate: unexpected keyword argument {key!r} (fields: {', '.join(_SIMULATE_OVERRIDES)})")
        kind, lo, lo_open = _SIMULATE_OVERRIDES[key]
        if kind is str:
            checked[key] = _text("simulate", key, value)
        elif kind is int:
            checked[key] = _integer("simulate", key, value, lo=lo)
        else:
            checked[key] = _number("simulate", key, value, lo=lo, lo_open=lo_open)
    summary_text, traces = _famvr.simulate(label, text, out, every, run, checked)
    summary = _json.loads(summary_text)
    result = {}
    for run_summary, (columns, arrays) in zip(summary["runs"], traces):
        result[run_summary["name"]] = {"summary": run_summary, "trace": dict(zip(columns, arrays))}
    return result


def _pandas():
    try:
        import pandas
        return pandas
    except ImportError:
        return None


def _frame(columns, frame):
    """A DataFrame when pandas is importable (frame=None) or asked for (frame=True); else the dict."""
    if frame is False:
        return columns
    pandas = _pandas()
    if pandas is None:
        if frame:
            raise ValueError("frame=True needs pandas, which is not importable")
        return columns
    return pandas.DataFrame(columns)


def _column(values):
    """float64 for numbers (None -> nan), str otherwise."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) or v is None for v in values):
        return _np.array([_np.nan if v is None else v for v in values], dtype=_np.float64)
    return _np.array([str(v) for v in values])


def sweep(study, threads=None, *, out=None, resume=False, shard="0/1", progress=True, frame=None):
    """The closed-loop simulator over a parameter space (famvr sweep; a study with "space").

    threads: OpenMP threads (default OMP_NUM_THREADS or all cores). out: also write
    DIR/results.csv and DIR/results.json (then resume and shard work as in famvr sweep);
    no files otherwise. Returns the result columns in the space's order (the swept fields by
    their path, then efficiency, IAE_rad_s, W_out_J, E_in_J, switches_plus, reversals_plus,
    chatter, max_units_plus, steps): a pandas DataFrame when pandas is importable (frame=None;
    frame=False: always a dict of numpy arrays), the same values as results.csv.
    """
    label, text = _study("sweep", study)
    threads = _threads("sweep", threads)
    out = "" if out is None else _text("sweep", "out", out)
    shard = _text("sweep", "shard", shard)
    if resume and not out:
        raise ValueError("sweep: resume needs out (the folder of the interrupted run)")
    r = _famvr.sweep(label, text, out, threads, bool(resume), shard, bool(progress))
    columns = {}
    for name, values in zip(r["fields"], r["field_values"]):
        columns[name] = _column(values)
    for name, kind, values in zip(r["metrics"], r["metric_kinds"], r["metric_values"]):
        if kind == "integer" and _np.isfinite(values).all():
            values = values.astype(_np.int64)
        elif kind == "boolean" and _np.isfinite(values).all():
            values = values != 0
        columns[name] = values
    return _frame(columns, frame)


def _with_folder(out, run, frame):
    """Runs run(folder) in `out` or in a temporary folder removed afterwards; returns read(folder)."""
    if out is not None:
        run(out)
        return read(out, frame)
    folder = _tempfile.mkdtemp(prefix="famvr_")
    try:
        run(folder)
        return read(folder, frame)
    finally:
        _shutil.rmtree(folder, ignore_errors=True)


def fit(data, *, actuator=None, out=None, force_order=2, strain_order=3, strain_model="polynomial", loss="none",
        loss_scale=None, with_constant=False, frame=None):
    """Fits F_fit(P) and eps_fit(P) to characterization data with Ceres (famvr fit).

    data: the CSV (pressure_kPa|pressure_Pa|pressure_bar, blocked_force_N and/or free_strain).
    actuator: a base actuator file (then FIT.json is a complete actuator file). out: the FIT.json
    path to write (the CLI's --out; FIT.curves.csv, FIT.residuals.csv beside it), otherwise a
    temporary folder. Returns {"fit": FIT.json's dict, "curves": ..., "residuals": ...}.
    """
    data = _text("fit", "data", data)
    actuator = None if actuator is None else _text("fit", "actuator", actuator)
    loss_scale = None if loss_scale is None else _number("fit", "loss_scale", loss_scale, 0.0, True)
    orders = [_integer("fit", name, value, 1) for name, value in (("force_order", force_order),
                                                                   ("strain_order", strain_order))]
    for name, value in zip(("force_order", "strain_order"), orders):
        if value > 7:  # --force-order / --strain-order: 1 .. 7 (FitCurve holds 8 coefficients)
            raise ValueError(f"fit: {name} must be between 1 and 7, got {value}")
    strain_model, loss = _text("fit", "strain_model", strain_model), _text("fit", "loss", loss)
    if strain_model not in ("polynomial", "log"):
        raise ValueError(f"fit: strain_model must be 'polynomial' or 'log', got {strain_model!r}")
    if loss not in ("none", "huber", "cauchy"):
        raise ValueError(f"fit: loss must be 'none', 'huber' or 'cauchy', got {loss!r}")
    args = (*orders, strain_model, loss, loss_scale, bool(with_constant))
    out = None if out is None else _text("fit", "out", out)

    def run_and_read(json_path):
        _famvr.fit(data, json_path, actuator, *args)
        stem = json_path[:-5] if json_path.endswith(".json") else json_path
        with open(json_path) as f:
            fitted = _json.load(f)
        return {"fit": fitted, "curves": read_csv(stem + ".curves.csv", frame),
                "residuals": read_csv(stem + ".residuals.csv", frame)}

    if out is not None:
        return run_and_read(out)
    folder = _tempfile.mkdtemp(prefix="famvr_")
    try:
        return run_and_read(_os.path.join(folder, "fit.json"))
    finally:
        _shutil.rmtree(folder, ignore_errors=True)


def transition_map(*, actuator=None, strain=0.15, psys_kPa=600.0, units=3, c_SF=1.0, model_error_grid=False,
                   grid_points=41, scale_min=0.8, scale_max=1.2, out=None, frame=None):
    """Table 2: every recruitment transition of batch and orderly x the eight controller scenarios,
    classified from exact one-sided limits (famvr transition-map; docs/model.md section 9).

    Returns the files famvr transition-map writes, read back (see read): "transition_map.json",
    "transition_map.csv" and, with model_error_grid, "transition_map_model_error.csv".
    """
    actuator = "" if actuator is None else _text("transition_map", "actuator", actuator)
    args = (_number("transition_map", "strain", strain), _number("transition_map", "psys_kPa", psys_kPa, 0.0, True),
            _integer("transition_map", "units", units, 2), _number("transition_map", "c_SF", c_SF, 0.0, True))
    grid = (bool(model_error_grid), _integer("transition_map", "grid_points", grid_points, 2),
            _number("transition_map", "scale_min", scale_min, 0.0, True),
            _number("transition_map", "scale_max", scale_max, 0.0, True))
    out = None if out is None else _text("transition_map", "out", out)
    return _with_folder(out, lambda d: _famvr.transition_map(actuator, *args, d, *grid), frame)


def tune(study, threads=None, *, out=None, frame=None):
    """PID gains and c_SF by NLopt (famvr tune): returns {"tune.json": dict, "history.csv": columns}."""
    label, text = _study("tune", study)
    threads = _threads("tune", threads)
    out = None if out is None else _text("tune", "out", out)
    return _with_folder(out, lambda d: _famvr.tune(label, text, d, threads), frame)


def tune_csf(study, threads=None, *, out=None, frame=None):
    """The smallest chatter-free c_SF per s_eps (famvr tune-csf): {"csf_curve.json", "csf_curve.csv"}."""
    label, text = _study("tune_csf", study)
    threads = _threads("tune_csf", threads)
    out = None if out is None else _text("tune_csf", "out", out)
    return _with_folder(out, lambda d: _famvr.tune_csf(label, text, d, threads), frame)


def export_mat(dir, mat_file):
    """famvr export --mat MAT_FILE DIR: every table and summary of DIR in one MAT-file."""
    return _json.loads(_famvr.export_mat(_text("export_mat", "dir", dir), _text("export_mat", "mat_file", mat_file)))


# ---------------------------------------------------------------------------------------------

def _csv_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def read_csv(path, frame=None):
    """A famvr CSV file as {column: array}: float64 where every non-empty field is a number
    (empty fields nan), str otherwise (the rule famvr export --mat uses); `#` lines are comments."""
    path = _text("read_csv", "path", path)
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#") and line.strip()]
    rows = list(_csv.reader(_io.StringIO("".join(lines))))
    if not rows:
        raise InputError(f"{path}: no header row")
    header, body = rows[0], rows[1:]
    for k, row in enumerate(body):
        if len(row) != len(header):
            raise InputError(f"{path}: row {k + 1}: {len(row)} fields, the header has {len(header)}")
    columns = {}
    for c, name in enumerate(header):
        texts = [row[c] for row in body]
        numbers = [None if t == "" else _csv_number(t) for t in texts]
        numeric = all(n is not None for n, t in zip(numbers, texts) if t != "") and (
            any(t != "" for t in texts) or not texts)
        columns[name] = (_np.array([_np.nan if n is None else n for n in numbers], dtype=_np.float64) if numeric
                         else _np.array(texts))
    return _frame(columns, frame)


def read(dir, frame=None):
    """Every result of a famvr output folder: {relative path: contents}, searched recursively.

    *.json -> the parsed object (summary.json, results.json, transition_map.json, manifest.json,
    ...); *.csv -> the columns (read_csv; a DataFrame when pandas is importable, frame=None).
    Sweep partial files (*.partial.csv) are skipped.
    """
    dir = _text("read", "dir", dir)
    if not _os.path.isdir(dir):
        raise InputError(f"{dir}: not a folder")
    out = {}
    for root, dirs, files in _os.walk(dir):
        dirs.sort()
        for name in sorted(files):
            path = _os.path.join(root, name)
            rel = _os.path.relpath(path, dir).replace(_os.sep, "/")
            if name.endswith(".json"):
                with open(path) as f:
                    try:
                        out[rel] = _json.load(f)
                    except ValueError as e:
                        raise InputError(f"{path}: not valid JSON ({e})") from None
            elif name.endswith(".csv") and not name.endswith(".partial.csv"):
                out[rel] = read_csv(path, frame)
    return out
