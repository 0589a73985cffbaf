#!/usr/bin/python3
"""Validates every shipped study and data file against docs/schema/ (python3-jsonschema).

Each file must parse with Python's strict json reader (no comments) and match its schema; then
mutated copies (unknown key, missing required key, wrong type, bad enum) must be rejected, so the
check can fail. Usage: check_schemas.py SOURCE_DIR. Exit 0 when all hold; prints "N passed, M failed".
"""
import copy
import glob
import json
import os
import sys

import warnings

warnings.filterwarnings("ignore", category=DeprecationWarning)
import jsonschema  # noqa: E402 (after the filter: RefResolver is deprecated in newer releases)

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
schema_dir = os.path.join(root, "docs", "schema")
schemas = {}
for path in sorted(glob.glob(os.path.join(schema_dir, "*.schema.json"))):
    with open(path, encoding="utf-8") as f:
        s = json.load(f)
    jsonschema.Draft202012Validator.check_schema(s)
    schemas[os.path.basename(path).split(".")[0]] = s
store = {s["$id"]: s for s in schemas.values()}

passed, failed = 0, 0


def validator(kind):
    resolver = jsonschema.RefResolver(base_uri=schemas[kind]["$id"], referrer=schemas[kind], store=store)
    return jsonschema.Draft202012Validator(schemas[kind], resolver=resolver)


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAILED:", what)


def errors(kind, doc):
    return list(validator(kind).iter_errors(doc))


def kind_of(path, doc):
    if os.path.basename(os.path.dirname(path)) == "studies-data":
        return "study"
    if "l0_m" in doc:
        return "actuator"
    if "r_pulley_m" in doc:
        return "arm"
    return None


files = sorted(glob.glob(os.path.join(root, "studies-data", "*.json")) +
               glob.glob(os.path.join(root, "data", "*.json")))
check(len(files) >= 6, f"expected the shipped study and data files, found {len(files)}")
seen_kinds = set()
for path in files:
    rel = os.path.relpath(path, root)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        doc = json.loads(text)  # strict: no comments, no trailing commas
    except json.JSONDecodeError as e:
        check(False, f"{rel}: not strict JSON: {e}")
        continue
    kind = kind_of(path, doc)
    check(kind is not None, f"{rel}: no schema for this file")
    if kind is None:
        continue
    seen_kinds.add(kind)
    check(isinstance(doc.get("description"), str) and doc["description"], f"{rel}: needs a \"description\"")
    errs = errors(kind, doc)
    check(not errs, f"{rel} against {kind}.schema.json: " + "; ".join(e.message for e in errs[:3]))
    # Mutations must be caught: the check is not vacuous.
    bad = copy.deepcopy(doc)
    bad["no_such_field"] = 1
    check(errors(kind, bad), f"{rel}: an unknown top-level key was accepted")
    if kind == "study":
        bad = copy.deepcopy(doc)
        bad.setdefault("controller", {})["c_SF"] = "1.1"
        check(errors(kind, bad), f"{rel}: a string c_SF was accepted")
        bad = copy.deepcopy(doc)
        bad["scheme"] = "random"
        check(errors(kind, bad), f"{rel}: an unknown scheme was accepted")
        for key, schema_kind in (("space", "sweep-space"), ("tune", "tune")):
            if key in doc:
                sub = doc[key] if key == "space" else doc[key]["training"]
                check(not errors("sweep-space", sub), f"{rel}: its {key} does not match sweep-space.schema.json")
                bad = copy.deepcopy(doc)
                target = bad[key] if key == "space" else bad[key]["training"]
                target["grid" if "grid" in target else "points"] = []
                check(errors(kind, bad), f"{rel}: an empty {key} space was accepted")
        if "tune" in doc:
            check(not errors("tune", doc["tune"]), f"{rel}: its tune object does not match tune.schema.json")
            bad = copy.deepcopy(doc)
            bad["tune"]["variables"][0]["name"] = "KX"
            check(errors(kind, bad), f"{rel}: an unknown tuning variable was accepted")
        if "tune_csf" in doc:
            bad = copy.deepcopy(doc)
            del bad["tune_csf"]["s_eps"]
            check(errors(kind, bad), f"{rel}: a tune_csf without s_eps was accepted")
    else:
        required = schemas[kind]["required"]
        bad = copy.deepcopy(doc)
        del bad[required[-1]]
        check(errors(kind, bad), f"{rel}: a file without {required[-1]} was accepted")
        bad = copy.deepcopy(doc)
        numeric = next(k for k, v in doc.items() if isinstance(v, (int, float)) and not isinstance(v, bool))
        bad[numeric] = -abs(doc[numeric]) - 1
        check(errors(kind, bad), f"{rel}: {numeric} < 0 was accepted")

for kind in ("study", "actuator", "arm"):
    check(kind in seen_kinds, f"no shipped file was checked against {kind}.schema.json")
for kind in ("study", "actuator", "arm", "sweep-space", "tune"):
    check(kind in schemas, f"docs/schema/{kind}.schema.json is missing")

print(f"schemas: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
