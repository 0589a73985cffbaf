"""famvr from Python: the FAM actuator model and famvr's studies, numpy in and out.

famvr is a C++ engine for variable-recruitment fluidic artificial muscle (FAM) bundles. This
package calls the same run functions as the ``famvr`` program (one implementation): the same
study files, the same validation and messages, the same numbers bit for bit.

    import famvr
    fam = famvr.Actuator.load("data/latex_fam.json")
    fam.force(600e3, 0.15)                              # N, at P = 600 kPa, eps = 0.15
    runs = famvr.simulate("studies-data/fig10.json", run="batch_csf")
    runs["batch_csf"]["summary"]["efficiency"], runs["batch_csf"]["trace"]["theta_deg"]
    table = famvr.sweep("studies-data/fig11.json", threads=2)   # columns (DataFrame with pandas)

A Python call for every command of the CLI, keyword arguments named as its flags in snake_case
(``psys_kPa`` for ``--psys-kPa``, ``c_SF`` for ``--c-sf``, ``out`` for ``--out``) with the CLI's
defaults (``defaults(name)`` gives them, from the C++ options struct):

    ========================================  =============================================
    famvr actuator                            actuator; Actuator (numpy arrays: force, invert, ...)
    famvr simulate / sweep / merge            simulate, sweep, merge
    famvr fit / synthesize-characterization   fit, synthesize_characterization
    famvr sensitivity / control-map           sensitivity, control_map
    famvr transition-map / force-strain       transition_map, force_strain
    famvr tune / tune-csf / anti-chatter      tune, tune_csf, anti_chatter
    famvr gsa                                 gsa
    famvr robust-csf / transition-risk        robust_csf, transition_risk
    famvr plan-characterization               plan_characterization
    famvr reproduce / export --mat            reproduce, export_mat
    any output folder                         read, read_csv
    ========================================  =============================================

(``famvr rerun`` and ``famvr plot`` start programs: the famvr executable, reports/plot.py.)
A command that writes files writes them to ``out=DIR`` exactly as the CLI does, or else to a
temporary folder removed afterwards; it returns the files read back, keyed by their path in the
folder (see :func:`read`). Units are SI for the actuator (Pa, m, N, m^3); the study commands
return the CLI's columns, units in their names.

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

__all__ = ["Actuator", "actuator", "InputError", "simulate", "sweep", "fit", "synthesize_characterization", "sensitivity",
           "control_map", "transition_map", "force_strain", "tune", "tune_csf", "anti_chatter", "gsa", "robust_csf",
           "transition_risk", "plan_characterization", "merge", "reproduce", "read", "read_csv", "export_mat",
           "data_path", "defaults"]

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
    "hysteresis": (float, 0.0, False), "min_dwell_s": (float, 0.0, False),
    "fluid": (str, None, False), "valve": (str, None, False), "valve_tau_s": (float, 0.0, True),
    "valve_C": (float, 0.0, True), "valve_b_c": (float, 0.0, True), "valve_dP_band_Pa": (float, 0.0, False),
}


def simulate(study, *, run=None, every=1, out=None, **overrides):
    """Closed-loop simulations of a study (famvr simulate; docs/model.md sections 5-7, 10).

    study: a study file path or a dict. run: only the run of that name. every: keep every K-th
    sample. out: also write DIR/NAME.csv and DIR/summary.json as famvr simulate does (no files
    otherwise). overrides: the fields famvr simulate's flags set in every run: scheme, scenario,
    c_SF, s_F, s_eps, KP, KI, KD, Ts_s, substeps, hysteresis, min_dwell_s, units, M_ext_kg,
    psys_kPa, duration_s, theta_start_deg, theta_end_deg, range_deg, center_deg, hold_before_s,
    hold_after_s, fluid, valve, valve_tau_s, valve_C, valve_b_c, valve_dP_band_Pa.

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
    summary_text, traces = _famvr.simulate(dict(study=label, study_text=text, out=out, every=every, run=run, **checked))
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
    r = _famvr.sweep(dict(study=label, study_text=text, out=out, threads=threads, resume=bool(resume), shard=shard,
                          progress=bool(progress)))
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


def _run_in_folder(fn, options, out, frame):
    """getattr(_famvr, fn)(options) writing to `out` (or a temporary folder): the folder read back."""
    out = None if out is None else _text(fn, "out", out)
    return _with_folder(out, lambda d: getattr(_famvr, fn)(dict(options, out=d)), frame)


def _study_command(fn, study, threads, out, frame, **extra):
    """A command of a study (a file, or a dict resolved from the current folder) and threads."""
    label, text = _study(fn, study)
    return _run_in_folder(fn, dict(extra, study=label, study_text=text, threads=_threads(fn, threads)), out, frame)


def _path_or_none(fn, name, value):
    return None if value is None else _text(fn, name, value)


def _sequence(value):
    return [value] if isinstance(value, (int, float, _np.integer, _np.floating)) else list(value)


def _hysteresis(fn, h):
    h = _number(fn, "hysteresis", h, 0.0)
    if h >= 1.0:
        raise ValueError(f"{fn}: hysteresis must be < 1 (a fraction of F_max), got {h}")
    return h


def _order(fn, name, value):
    value = _integer(fn, name, value, 1)
    if value > 7:  # --force-order / --strain-order: 1 .. 7 (FitCurve holds 8 coefficients)
        raise ValueError(f"{fn}: {name} must be between 1 and 7, got {value}")
    return value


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
    orders = [_order("fit", "force_order", force_order), _order("fit", "strain_order", strain_order)]
    strain_model, loss = _text("fit", "strain_model", strain_model), _text("fit", "loss", loss)
    if strain_model not in ("polynomial", "log"):
        raise ValueError(f"fit: strain_model must be 'polynomial' or 'log', got {strain_model!r}")
    if loss not in ("none", "huber", "cauchy"):
        raise ValueError(f"fit: loss must be 'none', 'huber' or 'cauchy', got {loss!r}")
    options = dict(data=data, actuator=actuator, force_order=orders[0], strain_order=orders[1],
                   strain_model=strain_model, loss=loss, loss_scale=loss_scale, with_constant=bool(with_constant))
    out = None if out is None else _text("fit", "out", out)

    def run_and_read(json_path):
        _famvr.fit(dict(options, out=json_path))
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


def transition_map(*, actuator=None, strain=0.15, psys_kPa=600.0, units=3, c_SF=1.0, hysteresis=0.0,
                   model_error_grid=False, grid_points=41, scale_min=0.8, scale_max=1.2, out=None, frame=None):
    """Table 2: every recruitment transition of batch and orderly x the eight controller scenarios,
    classified from exact one-sided limits (famvr transition-map; docs/model.md section 9).
    hysteresis > 0 (0 <= h < 1, X1-X3): also the falling branch.

    Returns the files famvr transition-map writes, read back (see read): "transition_map.json",
    "transition_map.csv" and, with model_error_grid, "transition_map_model_error.csv".
    """
    fn = "transition_map"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator), strain=_number(fn, "strain", strain),
                   psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True), units=_integer(fn, "units", units, 2),
                   c_SF=_number(fn, "c_SF", c_SF, 0.0, True), hysteresis=_hysteresis(fn, hysteresis),
                   model_error_grid=bool(model_error_grid), grid_points=_integer(fn, "grid_points", grid_points, 2),
                   scale_min=_number(fn, "scale_min", scale_min, 0.0, True),
                   scale_max=_number(fn, "scale_max", scale_max, 0.0, True))
    return _run_in_folder(fn, options, out, frame)


def control_map(*, actuator=None, strain=0.15, psys_kPa=600.0, units=3, c_SF=1.0, hysteresis=0.0, points=2001,
                range_factor=1.05, out=None, frame=None):
    """Figures 6-7: the plant's output force versus the control signal F_tot, batch and orderly x
    the eight scenarios (famvr control-map; docs/model.md section 7).

    Returns {"control_map.csv": columns, "control_map.json": dict} (see read).
    """
    fn = "control_map"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator), strain=_number(fn, "strain", strain),
                   psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True), units=_integer(fn, "units", units, 1),
                   c_SF=_number(fn, "c_SF", c_SF, 0.0, True), hysteresis=_hysteresis(fn, hysteresis),
                   points=_integer(fn, "points", points, 2),
                   range_factor=_number(fn, "range_factor", range_factor, 0.0, True))
    return _run_in_folder(fn, options, out, frame)


def force_strain(*, actuator=None, psys_kPa=600.0, units=3, c_SF=1.0, strain_points=61, out=None, frame=None):
    """Figures 8-9: the force-strain space of one bundle, its recruitment states and boundaries
    (famvr force-strain). Returns {"force_strain_states.csv", "force_strain_boundaries.csv",
    "force_strain.json"} (see read)."""
    fn = "force_strain"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator),
                   psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True), units=_integer(fn, "units", units, 1),
                   c_SF=_number(fn, "c_SF", c_SF, 0.0, True),
                   strain_points=_integer(fn, "strain_points", strain_points, 2))
    return _run_in_folder(fn, options, out, frame)


def actuator(*, actuator=None, pressure_kPa=None, strain=None, invert_force_N=None, units=3, psys_kPa=600.0):
    """famvr actuator: the force model at one point (pressure_kPa, strain), or with invert_force_N
    the smallest pressure giving that bundle force at strain (docs/model.md sections 2, 6). Returns
    the dict the command prints (force_N, kappa_F, free_strain, buckled, ..., or pressure_Pa,
    reachable, ...). For arrays use :class:`Actuator`."""
    fn = "actuator"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator),
                   pressure_kPa=None if pressure_kPa is None else _number(fn, "pressure_kPa", pressure_kPa, 0.0),
                   strain=None if strain is None else _number(fn, "strain", strain),
                   invert_force_N=None if invert_force_N is None else _number(fn, "invert_force_N", invert_force_N),
                   units=_integer(fn, "units", units, 1), psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True))
    return _json.loads(_famvr.actuator(options))


def sensitivity(*, actuator=None, pressure_kPa=None, strain=None, units=3, psys_kPa=600.0, fd_step=1e-5, grid=False,
                out=None, p_min_kPa=50.0, p_max_kPa=None, pressure_points=23, strain_points=41, frame=None):
    """Force sensitivities E33-E38 and bundle pressure sensitivities E29-E32, each by closed form,
    ceres::Jet and central differences (famvr sensitivity; docs/model.md sections 6, 8).

    One point (pressure_kPa, strain; grid=False): returns the dict famvr sensitivity prints, writes
    nothing. grid=True: the (P, eps) grid; returns {"sensitivity_grid.csv", "sensitivity_grid.json"}
    (written to out when given, as --grid --out DIR).
    """
    fn = "sensitivity"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator),
                   pressure_kPa=None if pressure_kPa is None else _number(fn, "pressure_kPa", pressure_kPa, 0.0, True),
                   strain=None if strain is None else _number(fn, "strain", strain, 0.0),
                   units=_integer(fn, "units", units, 1), psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True),
                   fd_step=_number(fn, "fd_step", fd_step, 0.0, True), grid=bool(grid),
                   p_min_kPa=_number(fn, "p_min_kPa", p_min_kPa, 0.0, True),
                   p_max_kPa=None if p_max_kPa is None else _number(fn, "p_max_kPa", p_max_kPa, 0.0, True),
                   pressure_points=_integer(fn, "pressure_points", pressure_points, 1),
                   strain_points=_integer(fn, "strain_points", strain_points, 1))
    if not grid:
        if out is not None:
            options["out"] = _text(fn, "out", out)  # refused as by the CLI: --out needs --grid
        return _json.loads(_famvr.sensitivity(options))
    return _run_in_folder(fn, options, out, frame)


def tune(study, threads=None, *, out=None, frame=None):
    """PID gains and c_SF by NLopt (famvr tune): returns {"tune.json": dict, "history.csv": columns}."""
    return _study_command("tune", study, threads, out, frame)


def tune_csf(study, threads=None, *, out=None, frame=None):
    """The smallest chatter-free c_SF per s_eps (famvr tune-csf): {"csf_curve.json", "csf_curve.csv"}."""
    return _study_command("tune_csf", study, threads, out, frame)


def anti_chatter(study, threads=None, *, out=None, frame=None):
    """The anti-chatter rules compared (famvr anti-chatter; docs/model.md sections 7, 10, 12): per
    s_eps and scheme the smallest chatter-free value of each rule (c_SF, hysteresis h, minimum
    dwell t_d, combinations) on the design set, and the evaluation set's metrics there.

    study: a file with an "anti_chatter" object (e.g. studies-data/anti_chatter.json) or a dict.
    Returns {"design_curves.csv", "anti_chatter.csv", "anti_chatter.json"} (see read).
    """
    return _study_command("anti_chatter", study, threads, out, frame)


def robust_csf(study, threads=None, *, fit=None, out=None, draws=None, alpha=None, resume=False, frame=None):
    """The chatter probability versus c_SF over plants drawn from a fit's uncertainty, the robust
    c_SF (X18) and its cost in IAE and efficiency (famvr robust-csf; docs/model.md X11, X17, X18).

    study: a file with a "robust_csf" object (e.g. studies-data/robust_csf.json) or a dict. fit: the fit
    file with covariance (famvr fit's output; overrides robust_csf.fit). draws, alpha: override the
    study's. resume: continue an interrupted run in out. Returns {"robust_csf.json",
    "chatter_vs_csf.csv", "chatter_by_trajectory.csv", "runs/results.csv", "runs/results.json"}.
    """
    fn = "robust_csf"
    extra = dict(fit=None if fit is None else _text(fn, "fit", fit),
                 draws=None if draws is None else _integer(fn, "draws", draws),
                 alpha=None if alpha is None else _number(fn, "alpha", alpha), resume=bool(resume))
    if resume and out is None:
        raise ValueError("robust_csf: resume needs out (the folder of the interrupted run)")
    return _study_command(fn, study, threads, out, frame, **extra)


def transition_risk(fit, *, actuator=None, draws=2000, seed=1, c_SF=(1.0,), strain=None, strain_points=50, units=3,
                    psys_kPa=600.0, threads=None, out=None, frame=None):
    """The static transition risk of a fit's uncertainty (famvr transition-risk; docs/model.md X19):
    plants drawn from FIT.json's covariance (X11), the controller on the nominal fit x c_SF; per
    scheme, transition k -> k+1 and strain the probabilities of jump up, jump down, dwell, none.

    fit: famvr fit's output (with covariance). c_SF: a number or a list. strain: one strain instead
    of strain_points strains from 0 to eps_fit(P_sys). Returns {"transition_risk.csv",
    "transition_risk.json"} (see read).
    """
    fn = "transition_risk"
    if strain is not None and strain_points != 50:
        raise ValueError("transition_risk: strain excludes strain_points (give one of them)")
    options = dict(fit=_text(fn, "fit", fit), actuator=_path_or_none(fn, "actuator", actuator),
                   draws=_integer(fn, "draws", draws), seed=_integer(fn, "seed", seed, 0),
                   c_SF=[_number(fn, "c_SF", c) for c in _sequence(c_SF)],
                   strain=None if strain is None else _number(fn, "strain", strain, 0.0),
                   strain_points=_integer(fn, "strain_points", strain_points, 1), units=_integer(fn, "units", units),
                   psys_kPa=_number(fn, "psys_kPa", psys_kPa, 0.0, True), threads=_threads(fn, threads))
    return _run_in_folder(fn, options, out, frame)


def plan_characterization(*, actuator=None, points=(6, 10, 14, 28, 56), noise_scales=(0.5, 1.0, 2.0),
                          force_sigma_N=2.0, strain_sigma=0.002, replicates=1, seed=1, draws=1000, c_SF_from=1.0,
                          c_SF_to=1.3, c_SF_count=31, alpha=0.05, arm=None, lift_deg=42.0, force_order=2,
                          strain_order=3, study=None, closed_loop_draws=None, threads=None, out=None, frame=None):
    """How many lab points make a c_SF safe (famvr plan-characterization): over point counts x noise
    levels, synthetic data of the actuator -> fit with covariance -> static transition risk (X19)
    on the c_SF grid and the static safe c_SF; with study (a robust-csf study file) also the
    closed-loop robust c_SF (X18) per cell. Deterministic under seed.

    Returns {"plan.csv", "plan_risk.csv", "plan.json"} and, with study, the cells' runs (see read).
    """
    fn = "plan_characterization"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator),
                   points=[_integer(fn, "points", n, 2) for n in _sequence(points)],
                   noise_scales=[_number(fn, "noise_scales", x) for x in _sequence(noise_scales)],
                   force_sigma_N=_number(fn, "force_sigma_N", force_sigma_N, 0.0),
                   strain_sigma=_number(fn, "strain_sigma", strain_sigma, 0.0),
                   replicates=_integer(fn, "replicates", replicates, 1), seed=_integer(fn, "seed", seed, 0),
                   draws=_integer(fn, "draws", draws), c_SF_from=_number(fn, "c_SF_from", c_SF_from, 0.0, True),
                   c_SF_to=_number(fn, "c_SF_to", c_SF_to, 0.0, True), c_SF_count=_integer(fn, "c_SF_count", c_SF_count),
                   alpha=_number(fn, "alpha", alpha), arm=_path_or_none(fn, "arm", arm),
                   lift_deg=_number(fn, "lift_deg", lift_deg), force_order=_order(fn, "force_order", force_order),
                   strain_order=_order(fn, "strain_order", strain_order),
                   study=_path_or_none(fn, "study", study),
                   closed_loop_draws=None if closed_loop_draws is None else _integer(fn, "closed_loop_draws",
                                                                                    closed_loop_draws),
                   threads=_threads(fn, threads))
    if options["replicates"] > 1000:
        raise ValueError(f"{fn}: replicates must be <= 1000, got {options['replicates']}")
    return _run_in_folder(fn, options, out, frame)


def gsa(study=None, threads=None, *, out=None, resume=False, shard="0/1", design_only=False, analyze=None, frame=None):
    """Global sensitivity analysis (famvr gsa; docs/model.md sections 14, 15): Sobol' indices S1, ST
    with bootstrap intervals (Saltelli design) or Morris screening of the study's outputs over its
    "gsa"."factors", or of the Ishigami / G test functions.

    study: a gsa study file. out: the output folder (otherwise a temporary one). resume, shard,
    design_only: as famvr gsa's flags. analyze=DIR: recompute the indices from DIR/results.csv (the
    study from study or DIR/study.json; written to out, default DIR). Returns the folder's files
    read back: "indices.csv" (output, factor, S1, S1_low, S1_high, ST, ... or mu, mu_star, sigma,
    ...), "indices.json", "convergence.csv", "design.csv", "results.csv", "study.json", ...
    """
    fn = "gsa"
    options = dict(study=_path_or_none(fn, "study", study), threads=_threads(fn, threads), resume=bool(resume),
                   shard=_text(fn, "shard", shard), design_only=bool(design_only),
                   analyze=_path_or_none(fn, "analyze", analyze))
    if analyze is not None and out is None:
        _famvr.gsa(options)
        return read(options["analyze"], frame)
    return _run_in_folder(fn, options, out, frame)


def synthesize_characterization(out=None, *, actuator=None, seed=20240611, repeats=3, force_sigma_N=2.0, strain_sigma=0.002,
                                frame=None):
    """Synthetic characterization data of an actuator (famvr synthesize-characterization): blocked
    force and free strain at 50 ... 700 kPa with Gaussian noise of known sigma, deterministic for
    a seed. out: the CSV to write (otherwise a temporary file). Returns its columns (read_csv)."""
    fn = "synthesize_characterization"
    options = dict(actuator=_path_or_none(fn, "actuator", actuator), seed=_integer(fn, "seed", seed, 0),
                   repeats=_integer(fn, "repeats", repeats, 1),
                   force_sigma_N=_number(fn, "force_sigma_N", force_sigma_N, 0.0),
                   strain_sigma=_number(fn, "strain_sigma", strain_sigma, 0.0))
    if options["repeats"] > 1000:
        raise ValueError(f"{fn}: repeats must be <= 1000, got {options['repeats']}")
    if out is not None:
        out = _text(fn, "out", out)
        _famvr.synthesize_characterization(dict(options, out=out))
        return read_csv(out, frame)
    folder = _tempfile.mkdtemp(prefix="famvr_")
    try:
        path = _os.path.join(folder, "characterization.csv")
        _famvr.synthesize_characterization(dict(options, out=path))
        return read_csv(path, frame)
    finally:
        _shutil.rmtree(folder, ignore_errors=True)


def merge(dirs, out, *, frame=None):
    """Joins the result folders of sharded sweeps (famvr sweep --shard K/M) into out/results.csv
    and out/results.json, byte for byte the table of a single run (famvr merge). Returns them."""
    if isinstance(dirs, (str, _os.PathLike)):
        raise TypeError("merge: dirs must be a list of folders, got a single path")
    dirs = [_text("merge", "dirs", d) for d in dirs]
    out = _text("merge", "out", out)
    _famvr.merge(dict(dirs=dirs, out=out))
    return read(out, frame)


def reproduce(out, *, quick=False, threads=None, frame=None):
    """Every figure and table of the study, one folder per part, and out/manifest.json (famvr
    reproduce). quick: coarse grids and short runs. Returns the summary famvr reproduce prints."""
    out = _text("reproduce", "out", out)
    return _json.loads(_famvr.reproduce(dict(out=out, quick=bool(quick), threads=_threads("reproduce", threads))))


def export_mat(dir, mat_file):
    """famvr export --mat MAT_FILE DIR: every table and summary of DIR in one MAT-file."""
    return _json.loads(_famvr.export_mat(dict(dir=_text("export_mat", "dir", dir),
                                              mat_file=_text("export_mat", "mat_file", mat_file))))


def defaults(command):
    """The CLI's defaults of a command's options, from its C++ options struct (e.g.
    ``defaults("transition_risk")["draws"]``); the keyword defaults of the functions here are the same."""
    return dict(_famvr.defaults[_text("defaults", "command", command)])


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
