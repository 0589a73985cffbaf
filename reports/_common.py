"""Helpers shared by the report and plot scripts of reports/ (standard library only).

Every script reads famvr's output files the same way: read_csv / read_json, num for a CSV field,
fmt for a number in REPORT.md, short for a factor's name, markdown_table for a table of REPORT.md.
"""

import csv
import json
import math


def read_csv(path):
    """A famvr CSV file as a list of {column: text} rows; lines starting with `#` are comments."""
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return [dict(zip(rows[0], r)) for r in rows[1:]]


def read_json(path):
    with open(path) as f:
        return json.load(f)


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
