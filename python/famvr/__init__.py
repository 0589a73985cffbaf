"""famvr from Python: the FAM actuator model and famvr's studies, numpy in and out.

famvr is a C++ engine for variable-recruitment fluidic artificial muscle (FAM) bundles. This
package calls the same run functions as the ``famvr`` program (one implementation): the same
study files, the same validation and messages, the same numbers bit for bit.

    import famvr
    fam = famvr.Actuator.load("data/latex_fam.json")
    fam.force(600e3, 0.15)                              # N, at P = 600 kPa, eps = 0.15
    runs = famvr.simulate("studies-data/fig10.json", run="batch_csf")
    runs["batch_csf"]["summary"]["efficiency"], runs["batch_csf"]["trace"]["theta_deg"]
    table = famvr.sweep("studies-data/fig11.json", threads=2)# columns (DataFrame with pandas)

A Python call for every command of the CLI, made from the command's own option table (one
declaration, studies/commands/): keyword arguments named as its flags in snake_case with the
case of the physics (``psys_kPa`` for ``--psys-kPa``, ``c_SF`` for ``--c-sf``, ``out`` for
``--out``), the CLI's defaults (``defaults(name)``), the CLI's checks and messages. ``commands()``
lists them all, with units, ranges and help; ``help(famvr.control_map)`` shows one.

A command returns its results in memory, never through a temporary folder: the files it would
write, parsed ({"control_map.csv": columns, "control_map.json": dict, ...}; a DataFrame per CSV
when pandas is importable, frame=None), simulate's runs ({name: {"summary", "trace"}}) and
sweep's table as columns. With ``out=DIR`` it also writes them exactly as the CLI does. Progress
goes to stderr only with ``progress=True``. Units are SI for the actuator (Pa, m, N, m^3); the
study commands return the CLI's columns, units in their names.

Errors: bad input raises :class:`InputError` (a ``ValueError``) with the CLI's message (the
text after ``famvr: error:``); a wrong type raises ``TypeError`` and a bad value or shape
``ValueError``, each naming the argument. Long runs release the GIL and use OpenMP threads.
"""

import copy as _copy
import csv as _csv
import io as _io
import json as _json
import math as _math
import os as _os

import numpy as _np

from . import _famvr
from ._famvr import InputError

__version__ = _famvr.__version__

# famvr rerun (also from here) repeats a run with the famvr program: the build's (beside this
# package in build/python/) or the one on PATH, unless FAMVR_BINARY names it.
if not _os.environ.get("FAMVR_BINARY"):
    _beside = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "..", "..", "famvr")
    _found = _beside if _os.path.isfile(_beside) else __import__("shutil").which("famvr")
    if _found:
        _os.environ["FAMVR_BINARY"] = _os.path.normpath(_found)

__all__ = ["Actuator", "InputError", "read", "read_csv", "data_path", "defaults", "commands"] + [
    c["python"] for c in _famvr.commands()]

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


_INT_MAX = 2**31 - 1  # the engine's int


def _integer(fn, name, value, lo=None, hi=_INT_MAX):
    """An int in [lo, hi] (hi: the engine's int unless a documented range is smaller); the value in
    every message, so 2**63 is "out of range", not a type error."""
    if isinstance(value, bool) or not isinstance(value, (int, _np.integer)):
        raise TypeError(f"{fn}: {name} must be an int, got {type(value).__name__} {value!r}")
    if lo is not None and value < lo:
        raise ValueError(f"{fn}: {name} must be >= {lo}, got {value}")
    if hi is not None and value > hi:
        raise ValueError(f"{fn}: {name} must be <= {hi}, got {value}")
    return int(value)


def _max_units():
    """N's documented upper bound (the option tables' --units range, docs/input_ranges.md)."""
    return int(next(o for o in _SPECS["simulate"]["options"] if o["python"] == "units")["range"]["hi"])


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
        or P = 0) and the extension rule (kappa_eps = 1 for eps < 0). With a "resistive" block
        (a fixed-end MU, docs/model.md section 17) the net force X25: -R(P, eps - eps_fit(P)) < 0
        at and past the free strain. P [Pa] >= 0, -1 < eps < 1."""
        P = _array("force", "P", P, lo=0.0, unit=" Pa")
        eps = _array("force", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        (p, e), shape = _broadcast("force", [("P", P), ("eps", eps)])
        return _shaped(self._impl.force(p, e, int(_np.prod(shape))), shape)

    @property
    def resistive(self):
        """True when the actuator carries a resistive block (X25, X26 apply)."""
        return self._impl.resistive

    def bulge_mm(self, P, eps):
        """Bulge w = (2 l0 / pi) sqrt(delta) [mm] of a compressed MU (X29), delta = eps - eps_fit(P)
        (eps_fit = 0 at P = 0); 0 where delta <= 0. P [Pa] >= 0, -1 < eps < 1."""
        P = _array("bulge_mm", "P", P, lo=0.0, unit=" Pa")
        eps = _array("bulge_mm", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        (p, e), shape = _broadcast("bulge_mm", [("P", P), ("eps", eps)])
        return _shaped(self._impl.bulge_mm(p, e, int(_np.prod(shape))), shape)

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
        --invert-force-N prints). p_sys [Pa] within the fits' range; 1 <= units <= 16 (the documented
        range of N)."""
        F = _array("invert", "F", F)
        eps = _array("invert", "eps", eps, lo=-1.0, hi=1.0, lo_open=True, hi_open=True)
        p_sys = _array("invert", "p_sys", p_sys, lo=0.0, lo_open=True, hi=self.pressure_max_Pa, unit=" Pa")
        units = _integer("invert", "units", units, lo=1, hi=_max_units())
        (f, e, s), shape = _broadcast("invert", [("F", F), ("eps", eps), ("p_sys", p_sys)])
        pressure, reachable = self._impl.invert(f, e, s, units, int(_np.prod(shape)))
        pressure = _shaped(pressure, shape)
        return (pressure, _shaped(reachable, shape)) if return_reachable else pressure


# ---------------------------------------------------------------------------------------------
# The commands: one function per command of famvr's command layer, made from its option table
# (_famvr.commands(): flag, keyword, kind, unit, range, default, help). The keywords, defaults,
# checks and messages are the CLI's; nothing here repeats an option.

def _plain(value):
    """A keyword argument as plain Python data (numpy scalars and arrays, paths, tuples)."""
    if isinstance(value, _os.PathLike):
        return _os.fspath(value)
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, _np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _csv_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def _csv_columns(text, where):
    """A famvr CSV text as {column: array}: float64 where every non-empty field is a number (empty
    fields nan), str otherwise (the rule famvr export --mat uses); `#` lines are comments."""
    lines = [line for line in _io.StringIO(text, newline="") if not line.startswith("#") and line.strip()]
    rows = list(_csv.reader(_io.StringIO("".join(lines))))
    if not rows:
        raise InputError(f"{where}: no header row")
    header, body = rows[0], rows[1:]
    for k, row in enumerate(body):
        if len(row) != len(header):
            raise InputError(f"{where}: row {k + 1}: {len(row)} fields, the header has {len(header)}")
    columns = {}
    for c, name in enumerate(header):
        texts = [row[c] for row in body]
        numbers = [None if t == "" else _csv_number(t) for t in texts]
        numeric = all(n is not None for n, t in zip(numbers, texts) if t != "") and (
            any(t != "" for t in texts) or not texts)
        columns[name] = (_np.array([_np.nan if n is None else n for n in numbers], dtype=_np.float64) if numeric
                         else _np.array(texts))
    return columns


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


def _table(columns):
    """An in-memory table of the engine as {column: array}: integers and booleans as such when
    every value is finite, values (texts, mixed) as arrays of float where they are all numbers."""
    out = {}
    for name, kind, values in columns:
        if kind == "integer" and _np.isfinite(values).all():
            values = values.astype(_np.int64)
        elif kind == "boolean" and _np.isfinite(values).all():
            values = values != 0
        elif kind == "value":
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) or v is None for v in values):
                values = _np.array([_np.nan if v is None else v for v in values], dtype=_np.float64)
            else:
                values = _np.array([str(v) for v in values])
        out[name] = values
    return out


def _files(files, frame):
    """The files a command kept in memory, parsed: *.json -> dict, *.csv -> columns."""
    out = {}
    for name in sorted(files):
        text = files[name]
        if name.endswith(".json"):
            out[name] = _json.loads(text)
        elif name.endswith(".csv") and not name.endswith(".partial.csv"):
            out[name] = _frame(_csv_columns(text, name), frame)
        else:
            out[name] = text
    return out


_SPECS = {c["python"]: c for c in _famvr.commands()}
# Arguments that are given first (positionally) when the command has them, in this order.
_POSITIONAL = ("study", "data", "fit", "dirs", "dir", "mat", "out")


def _call(name, arguments, progress=False):
    """Runs a command of the engine: (summary, files kept in memory, tables, exit code)."""
    given = {k: _plain(v) for k, v in arguments.items() if v is not None}
    return _famvr.call(name, given, bool(progress))


def _result(name, summary, files, tables, frame):
    """What a command function returns: its files (in memory, or read from `out`), tables, summary."""
    if name == "simulate":
        result = {}
        for run_summary, (_, columns) in zip(summary["runs"], tables):
            trace = {c: values for c, _, values in columns}
            result[run_summary["name"]] = {"summary": run_summary, "trace": trace}
        return result
    if name == "sweep":
        return _frame(_table(tables[0][1]), frame) if tables else summary
    out = _files(files, frame)
    if name == "fit":
        stem = [k[:-len(".curves.csv")] for k in out if k.endswith(".curves.csv")][0]
        return {"fit": out[stem + ".json"], "curves": out[stem + ".curves.csv"],
                "residuals": out[stem + ".residuals.csv"]}
    if name == "synthesize_characterization":
        return next(iter(out.values()))
    if not out:
        return summary
    return out


def _run(name, arguments, progress, frame):
    """A command function's body: the engine's call and its result (see _result)."""
    summary, files, tables, _ = _call(name, arguments, progress or name in ("rerun", "plot"))
    if name in ("rerun", "plot"):
        return summary
    return _result(name, summary, files, tables, frame)


def _make_command(spec):
    """The Python function of one command, written out with its keywords and defaults (Python binds
    the arguments itself), its docstring the option table's help."""
    name = spec["python"]
    options = spec["options"]
    first = [o for p in _POSITIONAL for o in options if o["python"] == p]
    rest = [o for o in options if o not in first]
    defaults = {o["python"]: spec["defaults"][o["python"]] for o in options}
    # Required arguments (but `out`: without it the files stay in memory) come first, positional.
    params = [o["python"] if o["required"] and o["python"] != "out" else f"{o['python']}=_defaults[{o['python']!r}]"
              for o in first]
    params += ["*"] + [f"{o['python']}=_defaults[{o['python']!r}]" for o in rest] + ["progress=False", "frame=None"]
    keys = ", ".join(f"{o['python']!r}: {o['python']}" for o in first + rest)
    source = (f"def {name}({', '.join(params)}):\n"
              f"    return _run({name!r}, {{{keys}}}, progress, frame)\n")
    namespace = {"_run": _run, "_defaults": defaults}
    exec(compile(source, f"<famvr.{name}>", "exec"), namespace)
    command = namespace[name]
    lines = [spec["description"].replace("\n", " "), "", f"famvr {spec['name']} from Python; the CLI's options:", ""]
    for o in options:
        unit = f" [{o['unit']}]" if o["unit"] and o["unit"] != "-" else ""
        rng = f" ({o['range']['text']})" if "range" in o else ""
        lines.append(f"{o['python']} ({o['flag']}): {o['help']}{unit}{rng}")
    lines += ["progress: progress lines on stderr (default: silent).",
              "frame: CSV tables as pandas DataFrames (None: when pandas is importable)."]
    command.__doc__ = "\n".join(lines)
    command.__module__ = __name__
    return command


for _name, _spec in _SPECS.items():
    globals()[_name] = _make_command(_spec)
del _name, _spec


def defaults(command):
    """The CLI's defaults of a command's options, from its option table (e.g.
    ``defaults("transition_risk")["draws"]``); the keyword defaults of the functions here are the same."""
    command = _text("defaults", "command", command)
    if command not in _SPECS:
        raise ValueError(f"defaults: famvr has no command {command!r} (commands: {', '.join(sorted(_SPECS))})")
    return _copy.deepcopy(_SPECS[command]["defaults"])


def commands():
    """Every command's option table: {python name: {"name", "description", "options", "defaults"}}."""
    return {k: dict(v) for k, v in _SPECS.items()}


# ---------------------------------------------------------------------------------------------

def read_csv(path, frame=None):
    """A famvr CSV file as {column: array}: float64 where every non-empty field is a number
    (empty fields nan), str otherwise (the rule famvr export --mat uses); `#` lines are comments."""
    path = _text("read_csv", "path", path)
    with open(path, newline="") as f:
        return _frame(_csv_columns(f.read(), path), frame)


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
