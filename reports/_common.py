"""Helpers shared by the report and plot scripts of reports/ (standard library only).

Every script reads famvr's output files the same way: read_csv / read_json, num for a CSV field,
fmt for a number in REPORT.md, short for a factor's name, markdown_table for a table of REPORT.md.
"""

import csv
import json
import math


class DataError(Exception):
    """A famvr output file that cannot be read as one (corrupt, truncated, not famvr's): plot.py and
    the report scripts print "famvr: error: <file>: <reason>" and exit 2."""


def read_csv(path):
    """A famvr CSV file as a list of {column: text} rows; lines starting with `#` are comments.
    DataError for a file without a header, a row with another number of cells than the header
    (a truncated file) or bytes that are not UTF-8."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(line for line in f if not line.startswith("#")))
    except UnicodeDecodeError as e:
        raise DataError(f"{path}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    except csv.Error as e:
        raise DataError(f"{path}: not a CSV table ({e})") from None
    if not rows:
        raise DataError(f"{path}: empty (no header)")
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(rows[0]):
            raise DataError(f"{path}: record {i} has {len(r)} cells, the header {len(rows[0])} (a truncated or "
                            f"edited file?)")
    return [dict(zip(rows[0], r)) for r in rows[1:]]


def read_json(path):
    """A JSON file; DataError when it is not JSON (a corrupt or truncated summary)."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except UnicodeDecodeError as e:
        raise DataError(f"{path}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: invalid JSON (line {e.lineno}, column {e.colno}: {e.msg})") from None


def num(x):
    """A CSV field as a float: nan for an empty field, "nan" or None."""
    return float(x) if x not in ("", "nan", None) else math.nan


def fmt(x, digits=4):
    """A number for the report: `digits` significant digits, ints as they are, "n/a" for None / nan."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if isinstance(x, int) and not isinstance(x, bool):
        return str(x)
    return f"{x:.{digits}g}"


def short(field):
    """A study field's last part ("controller.c_SF" -> "c_SF")."""
    return field.split(".")[-1]


def markdown_table(header, rows):
    """The lines of a markdown table (and the blank line after it); cells as str()."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return lines + [""]
