#!/usr/bin/env python3
"""Issue 12: Figure 11 (studies-data/fig11.json, 1200 lifts) on 1 thread with this build's famvr and
the previous main's, side by side in one run, as control steps per CPU second of each process
(user + system time: on a machine shared with other work only CPU time reflects per-core speed),
and their ratio; then this build's speed-up from 1 to 2 threads (wall time: meaningful only on an
otherwise idle machine). Each binary runs --rounds times, alternating; the best round counts.

  bench/compare_previous_main.py --famvr build/famvr [--previous PATH | --commit 4a1833d]

Without --previous, the previous main is built once from --commit in a temporary git worktree
(its build is kept in BUILD_DIR/previous_main_<commit>/ for the next run, with a copy of that
commit's study files (studies-data/, or studies/ before they moved there) and data/). The previous
main runs its own Figure 11 study (--previous-study; default that copy, or the source tree above a
--previous binary's build folder): it rejects today's data files, which gained fields ("description")
since.
Standard library only.
"""
import argparse
import csv
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def build_previous(commit, build_root):
    build = os.path.join(build_root, "previous_main_" + commit)
    binary = os.path.join(build, "famvr")
    if os.path.exists(binary):
        return binary
    shutil.rmtree(build, ignore_errors=True)  # an earlier, interrupted build (its source tree is gone)
    tree = tempfile.mkdtemp(prefix="famvr_prev_")
    os.rmdir(tree)
    print(f"bench: building the previous main ({commit}) in a temporary worktree {tree}", file=sys.stderr)
    subprocess.run(["git", "-C", SOURCE, "worktree", "add", "--detach", tree, commit], check=True)
    try:
        subprocess.run(["cmake", "-S", tree, "-B", build, "-DCMAKE_BUILD_TYPE=Release"], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", build, "-j", str(os.cpu_count() or 2), "--target", "famvr"], check=True)
        for folder in ("studies-data", "studies", "data"):  # its own study and data files, for --previous-study
            if os.path.isdir(os.path.join(tree, folder)):
                shutil.copytree(os.path.join(tree, folder), os.path.join(build, "source", folder), dirs_exist_ok=True)
    finally:
        subprocess.run(["git", "-C", SOURCE, "worktree", "remove", "--force", tree], check=False)
    return binary


def run_sweep(famvr, study, threads):
    """One famvr sweep as its own process: (CPU seconds, wall seconds, control steps)."""
    out = tempfile.mkdtemp(prefix="famvr_bench_")
    try:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.monotonic()
        subprocess.run([famvr, "sweep", "--study", study, "--out", out, "--threads", str(threads)], check=True,
                       stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
        wall = time.monotonic() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        with open(os.path.join(out, "results.csv"), newline="") as f:
            steps = sum(int(float(row["steps"])) for row in csv.DictReader(f))
        return cpu, wall, steps
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--famvr", required=True, help="this build's famvr")
    parser.add_argument("--previous", help="the previous main's famvr (default: build it from --commit)")
    parser.add_argument("--commit", default="4a1833d", help="the previous main's commit (default 4a1833d)")
    parser.add_argument("--build-dir", default=os.path.join(SOURCE, "build"), help="where to keep its build")
    parser.add_argument("--study", default=os.path.join(SOURCE, "studies-data", "fig11.json"))
    parser.add_argument("--previous-study",
                        help="the previous main's own copy of the study (default: the copy kept with its build, "
                             "else ../studies-data/ or ../studies/ next to the previous famvr's folder, "
                             "else --study)")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    if args.rounds < 1:
        parser.error("--rounds must be >= 1")
    previous = args.previous or build_previous(args.commit, args.build_dir)
    previous_study = args.previous_study
    if previous_study is None:  # the copy kept with its build, or the source tree above an in-tree build folder
        name = os.path.basename(args.study)
        here = os.path.dirname(os.path.abspath(previous))
        bases = (os.path.join(here, "source"), os.path.join(here, ".."))
        candidates = [os.path.join(base, folder, name) for base in bases for folder in ("studies-data", "studies")]
        previous_study = next((c for c in candidates if os.path.exists(c)), args.study)
    print(f"bench: the previous build runs {previous_study}", file=sys.stderr)
    for path in (args.famvr, previous):
        if not os.access(path, os.X_OK):
            parser.error(f"not an executable: {path}")

    label = f"previous main {args.commit}" if not args.previous else f"previous ({args.previous})"
    best = {"new": None, "previous": None}
    steps = {}
    for r in range(args.rounds):
        for key, binary, study in (("previous", previous, previous_study), ("new", args.famvr, args.study)):
            cpu, wall, n = run_sweep(binary, study, 1)
            steps[key] = n
            print(f"bench: round {r + 1} {key}: {cpu:.3f} CPU s, {wall:.3f} wall s, {n} steps", file=sys.stderr)
            if best[key] is None or cpu < best[key][0]:
                best[key] = (cpu, wall)
    if steps["new"] != steps["previous"]:
        print(f"bench: error: the two builds simulated different step counts: {steps}", file=sys.stderr)
        return 1
    rate_prev = steps["previous"] / best["previous"][0]
    rate_new = steps["new"] / best["new"][0]
    print(f"fig11 on 1 thread ({steps['new']} control steps; whole process, best of {args.rounds} rounds):")
    print(f"  {label:<28} {best['previous'][0]:7.3f} CPU s   {rate_prev / 1e6:6.3f} M steps per CPU second")
    print(f"  {'this build':<28} {best['new'][0]:7.3f} CPU s   {rate_new / 1e6:6.3f} M steps per CPU second")
    print(f"  ratio this / previous: {rate_new / rate_prev:.3f} (goal >= 1.4; stretch 5 M steps/s/core)")

    one = min(run_sweep(args.famvr, args.study, 1)[1] for _ in range(args.rounds))
    two = min(run_sweep(args.famvr, args.study, 2)[1] for _ in range(args.rounds))
    print(f"this build, wall time 1 thread {one:.3f} s, 2 threads {two:.3f} s: speed-up {one / two:.2f} "
          f"(meaningful only on an otherwise idle machine; load average {os.getloadavg()[0]:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
