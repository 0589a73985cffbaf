#!/bin/sh
# `pip install .` works offline and the installed package runs from any folder (issue 27): a fresh
# venv with Debian's packages (--system-site-packages: numpy, matplotlib, setuptools, wheel),
# `pip install --no-build-isolation --no-index SOURCE` reusing BUILD_DIR through
# FAMVR_CMAKE_BUILD_DIR (only the module target is built there, already up to date after a build),
# then, in another folder with nothing of the build or source tree on sys.path, `import famvr`:
# the installed data and studies are found, and examples/python/quickstart.py runs.
# Usage: test_pip_install.sh PYTHON BUILD_DIR SOURCE_DIR
set -eu
python=$1
build=$(cd "$2" && pwd)
source=$(cd "$3" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/famvr_pip_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
unset FAMVR_DATA_DIR FAMVR_STUDIES_DIR FAMVR_REPORTS_DIR PYTHONPATH
fail() { echo "FAILED: $*"; exit 1; }

"$python" -m venv --system-site-packages "$tmp/venv" || fail "python3 -m venv (Debian's python3-venv)"
venv_python="$tmp/venv/bin/python"
start=$(date +%s)
# setuptools' own build files go to BUILD_DIR/pip then (setup.py), not into SOURCE_DIR.
FAMVR_CMAKE_BUILD_DIR="$build" PIP_DISABLE_PIP_VERSION_CHECK=1 \
  "$venv_python" -m pip install --no-build-isolation --no-index "$source" >"$tmp/pip.log" 2>&1 ||
  { cat "$tmp/pip.log"; fail "pip install --no-build-isolation $source"; }
echo "pip install: $(($(date +%s) - start)) s"

mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
"$venv_python" - "$tmp/venv" <<'EOF' || fail "the installed package"
import os
import sys

import famvr

venv = os.path.realpath(sys.argv[1])
where = os.path.realpath(famvr.__file__)
assert where.startswith(venv + os.sep), f"famvr imported from {where}, not from the venv {venv}"
data = os.path.realpath(famvr.data_path("arm.json"))
assert data.startswith(venv + os.sep) and os.path.isfile(data), f"data_path: {data}"
studies = os.path.join(os.path.dirname(os.path.dirname(data)), "studies")
for name in ("fig10.json", "fig11.json", "gsa_lift.json", "robust_csf.json"):
    assert os.path.isfile(os.path.join(studies, name)), f"no installed study {name} in {studies}"
fam = famvr.Actuator.load()  # the default actuator: the installed data/latex_fam.json
assert abs(fam.force(600e3, 0.0) - 371.004) < 1e-3, fam.force(600e3, 0.0)
# A shipped study as installed: its "../data/..." paths resolve to the installed data.
famvr.simulate(os.path.join(studies, "fig10.json"), run="batch_csf", out="fig10")
with open(os.path.join("fig10", "summary.json")) as f:
    summary = f.read()
actuator_file = os.path.join(os.path.dirname(famvr.data_path("arm.json")), "latex_fam.json")
assert f'"file": "{actuator_file}"' in summary, f"fig10.json's actuator is not {actuator_file}"
print(f"famvr {famvr.__version__} from {os.path.dirname(where)}: data and studies found")
EOF
MPLBACKEND=Agg "$venv_python" "$source/examples/python/quickstart.py" "$tmp/elsewhere" >quickstart.txt 2>&1 ||
  { cat quickstart.txt; fail "examples/python/quickstart.py with the venv's python"; }
grep -q "efficiency" quickstart.txt || { cat quickstart.txt; fail "quickstart printed no efficiency"; }
[ -s "$tmp/elsewhere/quickstart.png" ] || fail "no quickstart.png"
echo "pip install: 1 passed, 0 failed"
