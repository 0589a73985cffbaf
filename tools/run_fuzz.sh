#!/bin/sh
# Runs every libFuzzer target of fuzz/ (built by `make fuzz` in BUILD_DIR) for
# SECONDS each: first the reproducers of fuzz/regressions/<target>/ (each must
# pass), then fuzzing from the seed corpus fuzz/corpus/<target>/ into a work
# corpus under BUILD_DIR (the repository's corpus is never modified).
# Exit status non-zero when any target crashes, leaks, hangs (10 s per input) or
# exceeds 2 GB; the last line counts the targets: "fuzz: N passed, N failed".
# Usage: tools/run_fuzz.sh BUILD_DIR SECONDS [TARGET...]
set -eu
build=$1
seconds=$2
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
targets=${*:-"fuzz_csv fuzz_characterization_csv fuzz_recording_csv fuzz_actuator_json fuzz_arm_json fuzz_study_json fuzz_sweep_space fuzz_sweep_partial fuzz_merge_input"}
status=0
passed=0
failed=0
for t in $targets; do
  ok=1
  exe="$build/fuzz/$t"
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t/"
  mkdir -p "$work" "$artifacts"
  if [ -d "$root/fuzz/regressions/$t" ] && [ -n "$(ls "$root/fuzz/regressions/$t")" ]; then
    echo "famvr fuzz: $t: regressions"
    if ! "$exe" -runs=1 "$root"/fuzz/regressions/$t/* >"$build/$t.regressions.log" 2>&1; then
      echo "famvr fuzz: $t: a regression input fails (see $build/$t.regressions.log)"
      tail -30 "$build/$t.regressions.log"
      ok=0
    fi
  fi
  echo "famvr fuzz: $t: ${seconds} s"
  if "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$artifacts" "$work" "$root/fuzz/corpus/$t" >"$build/$t.log" 2>&1; then
    grep -E '^(stat::number_of_executed_units|Done)' "$build/$t.log" | tr '\n' ' '
    echo
  else
    echo "famvr fuzz: $t FAILED (log $build/$t.log, reproducer in $artifacts)"
    tail -30 "$build/$t.log"
    ok=0
  fi
  if [ $ok = 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); status=1; fi
done
echo "fuzz: $passed passed, $failed failed"
exit $status
