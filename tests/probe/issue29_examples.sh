#!/usr/bin/env bash
# Issue 29's examples, tried again as a hostile user: each line prints "example -> exit code, the
# message's start". Every one must exit 2 naming the file / field, or 0 with a correct result; no
# exit 1, no signal, no traceback. Not part of ctest; the results are in the issue's note.
# Usage: tests/probe/issue29_examples.sh BUILD_DIR [WORK_DIR]
set -u
BUILD=$(cd "${1:?build folder}" && pwd); F="$BUILD/famvr"
SRC=$(cd "$(dirname "$0")/../.." && pwd); D=$SRC/data
W=${2:-$(mktemp -d "${TMPDIR:-/tmp}/famvr_issue29.XXXXXX")}; mkdir -p "$W"; cd "$W" || exit 1
probe() {  # probe LABEL COMMAND...
  local label=$1; shift
  "$@" >"p.out" 2>"p.err" </dev/null; local rc=$?
  local msg; msg=$(grep -m1 -E "error|Traceback|warning" p.err | cut -c1-150)
  [ -z "$msg" ] && msg=$(head -c 150 p.out | tr '\n' ' ')
  printf '%-58s -> %3s  %s\n' "$label" "$rc" "$msg"
}
lift() {  # lift FILE EXTRA-JSON: a short lift with the defaults
  echo "{\"scheme\": \"batch\", \"trajectory\": {\"theta_start_deg\": 0, \"theta_end_deg\": 42, \"duration_s\": 0.8, \"hold_before_s\": 0.1, \"hold_after_s\": 0.3}$2}" > "$1"
}
lift base.json ""
probe "air, first_order tau 10 s, 5 s hold"             "$F" simulate --study base.json --fluid air --valve first_order --valve-tau-s 10 --hold-after-s 5 --out o1
probe "air iso6358 C 1e-300"                            "$F" simulate --study base.json --fluid air --valve iso6358 --valve-c 1e-300 --out o2
probe "actuator --strain -0.3"                          "$F" actuator --pressure-kPa 300 --strain -0.3
probe "actuator --pressure-kPa 100000 --strain 0.1"     "$F" actuator --pressure-kPa 100000 --strain 0.1
probe "first_order tau 1e-6 incompressible (vs ideal)"  "$F" simulate --study base.json --valve first_order --valve-tau-s 1e-6 --out o3
"$F" simulate --study base.json --out o3i >/dev/null 2>&1
python3 - o3 o3i <<'PY'
import json, sys
a, b = (json.load(open(d + "/summary.json"))["runs"][0]["E_in_J"] for d in sys.argv[1:3])
print("%-58s -> E_in %.5g J vs ideal %.5g J (rel %.2e)" % ("  tau -> 0 limit", a, b, abs(a - b) / b))
PY
"$F" fit --data $D/latex_characterization.csv --out fit.json >/dev/null 2>&1
probe "transition-risk --draws 1e9"                     "$F" transition-risk --fit fit.json --draws 1000000000 --out o4
python3 -c "
import json; j=json.load(open('fit.json'))
def scale(o):
    if isinstance(o, dict):
        for k, v in o.items():
            if k == 'covariance': o[k] = [[x * 1e300 for x in row] for row in v]
            else: scale(v)
scale(j); json.dump(j, open('fit_huge.json', 'w'))"
probe "transition-risk fit covariance x 1e300"          "$F" transition-risk --fit fit_huge.json --draws 20 --strain-points 3 --out o5
probe "transition-risk --c-sf 11"                       "$F" transition-risk --fit fit.json --c-sf 11 --out o6
probe "transition-risk --strain 0.9 (beyond eps_fit)"   "$F" transition-risk --fit fit.json --strain 0.9 --out o7
probe "plan-characterization --draws 1e9"               "$F" plan-characterization --draws 1000000000 --out o8
python3 -c "
import json; j=json.load(open('$SRC/studies-data/robust_csf.json'))
for k in ('actuator','arm'):
    if isinstance(j.get(k), str): j[k] = '$SRC/studies-data/' + j[k]
j['robust_csf']['fit'] = 'fit_huge.json'; json.dump(j, open('rcsf_huge.json', 'w'))
j['robust_csf']['fit'] = 'fit.json'; json.dump(j, open('rcsf.json', 'w'))"
probe "robust-csf fit covariance x 1e300"               "$F" robust-csf --study rcsf_huge.json --draws 4 --threads 1 --out o9
probe "robust-csf --draws 1e9"                          "$F" robust-csf --study rcsf.json --draws 1000000000 --out o10
printf 'trajectory.duration_s\n0.3\n0.5\n' > results.csv
python3 -c "
import json; j=json.load(open('base.json')); j['space']={'points_file':'results.csv'}; json.dump(j, open('sweep.json','w'))"
probe "sweep --out . with points_file results.csv"      "$F" sweep --study sweep.json --threads 1 --out .
probe "  (the design is intact)"                        head -1 results.csv
# (--resume with a tampered row, efficiency 12.5 / nan: CliHardening.MergeAndResumeDoNotTrustEditedRows)
"$F" sweep --study sweep.json --threads 1 --out sw2 >/dev/null 2>&1
probe "sweep rerun (points_file)"                        "$F" rerun sw2
mkdir -p pl && cp sw2/results.csv pl/ && echo '{"broken": ' > pl/results.json
probe "plot of a corrupt summary"                       "$F" plot pl
head -c 40 sw/results.csv > pl/results.csv; rm -f pl/results.json
probe "plot of a truncated CSV"                         "$F" plot pl
for v in abc -3 0; do probe "OMP_NUM_THREADS=$v sweep"  env OMP_NUM_THREADS=$v "$F" sweep --study sweep.json --out s_$v; done
lift v1.json ', "valve": {"model": "ideal", "tau_s": 0.01}'
probe "tau_s on an ideal valve"                         "$F" simulate --study v1.json --out o11
lift v2.json ', "valve": {"model": "first_order", "C_m3_per_s_Pa": 1e-8}'
probe "C on a first_order valve"                        "$F" simulate --study v2.json --out o12
lift v3.json ', "valve": {"tau_s": 0.01}'
probe "valve without model"                             "$F" simulate --study v3.json --out o13
lift b2.json ', "bundle": {"units": [{"actuator": "'$D'/latex_fam.json", "count": 2}]}'
probe "--units 3 with a listed bundle"                  "$F" simulate --study b2.json --units 3 --out o14
lift b3.json ', "arm": {"file": "'$D'/arm.json", "units_per_bundle": 3}, "bundle": {"units": [{"actuator": "'$D'/latex_fam.json", "count": 2}]}'
probe "arm.units_per_bundle 3 vs a bundle of 2"         "$F" simulate --study b3.json --out o15
probe "listed bundle of 2, arm file's default N"        "$F" simulate --study b2.json --out o16
probe "  rerun of it"                                   "$F" rerun o16
probe "air iso6358 C 1e-5 (3.3 s)"                      "$F" simulate --study base.json --fluid air --valve iso6358 --valve-c 1e-5 --hold-after-s 2.4 --out o17
probe "control-map --points 1000000"                    "$F" control-map --points 1000000 --out o18
probe "first_order tau_s 1e-9"                          "$F" simulate --study base.json --valve first_order --valve-tau-s 1e-9 --out o19
probe "iso6358 C 1e-4"                                  "$F" simulate --study base.json --fluid air --valve iso6358 --valve-c 1e-4 --out o20
printf '\xef\xbb\xbf"trajectory.duration_s"\n0.3\n' > bom.csv
python3 -c "
import json; j=json.load(open('base.json')); j['space']={'points_file':'bom.csv'}; json.dump(j, open('sweep_bom.json','w'))"
probe "points_file with a BOM and a quoted header"      "$F" sweep --study sweep_bom.json --threads 1 --out o21
ln -sf loop_a loop_b; ln -sf loop_b loop_a
probe "a symlink loop as --study"                       "$F" simulate --study loop_a --out o22
echo x > afile
probe "an output folder that is a file"                  "$F" control-map --points 5 --out afile/x
N300=$(printf 'n%.0s' $(seq 300)); lift long.json ", \"name\": \"$N300\""
probe "a 300-character run name"                        "$F" simulate --study long.json --out o23
probe "export --mat of a folder"                        "$F" export --mat o16.mat o16
probe "  rerun of the MAT-file"                         "$F" rerun o16.mat
probe "synthesize-characterization and its rerun"       sh -c "'$F' synthesize-characterization --out syn/c.csv && '$F' rerun syn/c.csv"
if python3 -c "import famvr" 2>/dev/null; then
  probe "Python Actuator.force(1e12, 0.1)"  python3 -c "import famvr; print(famvr.Actuator().force(1e12, 0.1))"
  probe "Python invert(units=2**63)"        python3 -c "import famvr; famvr.Actuator().invert(100.0, 0.1, units=2**63)"
  probe "Python units=17"                   python3 -c "import famvr; famvr.Actuator().invert(100.0, 0.1, units=17)"
  probe "Python defaults('nope')"           python3 -c "import famvr; famvr.defaults('nope')"
  probe "Python control_map(units=2j)"      python3 -c "import famvr; famvr.control_map(units=2j)"
fi
echo "work folder: $W"
