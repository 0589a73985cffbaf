#!/bin/sh
# famvr installs and runs on its own (issue 17): cmake --install to a temporary prefix, run the
# installed famvr from another folder with nothing of the build or source tree in reach (no
# FAMVR_* variables; the binary holds no path of the source tree), check that it reads the
# installed data, and build a tiny C++ program against the installed CMake package.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR [consumer]
set -eu
build=$1
source=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/famvr_install_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
unset FAMVR_DATA_DIR FAMVR_STUDIES_DIR FAMVR_REPORTS_DIR
fail() { echo "FAILED: $*"; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "cmake --install"; }
famvr="$tmp/prefix/bin/famvr"
for f in bin/famvr share/famvr/data/latex_fam.json share/famvr/data/arm.json share/famvr/studies/fig10.json \
         share/famvr/reports/plot.py share/famvr/reports/report.py share/famvr/docs/model.md \
         share/famvr/docs/schema/study.schema.json include/famvr/core/actuator.h lib/cmake/famvr/famvrConfig.cmake; do
  [ -e "$tmp/prefix/$f" ] || fail "not installed: $f"
done
# Every shipped study file (the source's studies-data/) in share/famvr/studies.
for f in "$source"/studies-data/*.json; do
  [ -e "$tmp/prefix/share/famvr/studies/$(basename "$f")" ] || fail "not installed: share/famvr/studies/$(basename "$f")"
done
# No compiled-in path of the build machine.
if grep -q -F "$source" "$famvr"; then fail "the installed famvr contains the source path $source"; fi
if grep -q -F "$(cd "$build" && pwd)" "$famvr"; then fail "the installed famvr contains the build path"; fi

mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
"$famvr" actuator --pressure-kPa 600 --strain 0 >out.json 2>err.txt || { cat err.txt; fail "famvr actuator"; }
grep -q '"force_N": 371.00' out.json || { cat out.json; fail "blocked force at 600 kPa is not 371.00 N"; }
printf '{"scheme": "batch", "trajectory": {"theta_start_deg": 0, "theta_end_deg": 20, "duration_s": 0.3, "hold_before_s": 0.05, "hold_after_s": 0.05}}' >study.json
"$famvr" simulate --study study.json --out run >/dev/null 2>err.txt || { cat err.txt; fail "famvr simulate"; }
grep -q "\"file\": \"$tmp/prefix/share/famvr/data/latex_fam.json\"" run/summary.json ||
  fail "the default actuator was not read from the installed data"
# Without the installed data, the search fails with a message naming what to set (nothing else found).
mv "$tmp/prefix/share/famvr/data" "$tmp/prefix/share/famvr/data.hidden"
if "$famvr" simulate --study study.json --out run2 >/dev/null 2>err.txt; then fail "ran without its data"; fi
grep -q "FAMVR_DATA_DIR" err.txt || { cat err.txt; fail "no hint at FAMVR_DATA_DIR"; }
FAMVR_DATA_DIR="$tmp/prefix/share/famvr/data.hidden" "$famvr" simulate --study study.json --out run3 >/dev/null 2>err.txt ||
  { cat err.txt; fail "FAMVR_DATA_DIR was not used"; }
mv "$tmp/prefix/share/famvr/data.hidden" "$tmp/prefix/share/famvr/data"
# An installed study file reads the installed data through its own "../data/..." references.
"$famvr" simulate --study "$tmp/prefix/share/famvr/studies/fig10.json" --run batch_csf --duration-s 0.3 --out run4 \
  >/dev/null 2>err.txt || { cat err.txt; fail "famvr simulate of the installed fig10.json"; }
grep -q "\"file\": \"$tmp/prefix/share/famvr/data/latex_fam.json\"" run4/summary.json ||
  fail "the installed fig10.json did not read the installed data"
echo "installed famvr: ok"

if [ "${3:-}" = "consumer" ]; then
  cmake -S "$source/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
    -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "configure the consumer"; }
  cmake --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "build the consumer"; }
  [ "$("$tmp/consumer/consumer")" = "371.004" ] || fail "the consumer printed $("$tmp/consumer/consumer")"
  echo "find_package(famvr) consumer: ok"
fi
echo "install: 1 passed, 0 failed"
