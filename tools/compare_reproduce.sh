#!/bin/bash
# Usage: compare_reproduce.sh OLD_FAMVR OLD_SRC NEW_FAMVR NEW_SRC
# Runs `famvr reproduce` with both builds and compares every file byte for byte,
# with wall times, the output folder, the source folder and the commit masked.
set -eu
old=$1; olds=$2; new=$3; news=$4; d=$(mktemp -d)
(cd "$olds" && "$old" reproduce --out $d/old >/dev/null 2>&1)
(cd "$news" && "$new" reproduce --out $d/new >/dev/null 2>&1)
mask() { sed -E -e "s@$olds|$news@SRC@g" -e "s@$d/(old|new)@OUT@g" \
  -e 's/"([a-z_]*wall_s|wall_time_s|elapsed_s|git_commit|commit|control_steps_per_s|simulations_per_s|[a-z_]*per_s)": *("[^"]*"|[0-9.eE+-]+)/"\1": MASKED/g' "$1"; }
n=0; bad=0
for f in $(cd $d/old && find . -type f | sort); do
  n=$((n+1))
  if ! cmp -s <(mask $d/old/$f) <(mask $d/new/$f); then echo "DIFF $f"; diff <(mask $d/old/$f) <(mask $d/new/$f) | head -4; bad=$((bad+1)); fi
done
echo "files compared: $n, differing after masking: $bad, only in new: $(comm -13 <(cd $d/old && find . -type f | sort) <(cd $d/new && find . -type f | sort) | wc -l)"
rm -rf "$d"
