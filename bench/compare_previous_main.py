#!/usr/bin/env python3
"""Issue 12: Figure 11 (studies-data/fig11.json, 1200 lifts) on 1 thread with this build's famvr and
the previous main's, side by side in one run, as control steps per CPU second of each process
(user + system time: on a machine shared with other work only CPU time reflects per-core speed),
and their ratio; then this build's speed-up from 1 to 2 threads (wall time: meaningful only on an
otherwise idle machine). Each binary runs --rounds times, alternating; the best round counts.

  bench/compare_previous_main.py --famvr build/famvr [--previous PATH | --commit c0ae118]

Issue 33 adds the sweep overhead per point: --sweep-points N (default 10^5) 10-sample lifts on 1 thread
with both binaries, CPU per point and peak RSS (--only-sweep-overhead runs only that).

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


def overhead_study(path, points, data_dir):
    """Issue 33: a sweep of `points` 10-sample lifts (Ts 1 ms, a 10 ms lift, no holds) over c_SF x range x KP."""
    import json
    c_sf = 100 if points >= 10000 else 10
    ranges = max(1, points // (c_sf * 10))
    study = {"name": "sweep_overhead",
             "actuator": os.path.join(data_dir, "latex_fam.json"), "arm": os.path.join(data_dir, "arm.json"),
             "scheme": "batch", "controller": {"scenario": "corrected", "c_SF": 1.1, "Ts_s": 0.001},
             "trajectory": {"range_deg": 30, "center_deg": 0, "duration_s": 0.01, "hold_before_s": 0,
                            "hold_after_s": 0},
             "space": {"grid": [{"field": "controller.c_SF", "from": 1.0, "to": 1.3, "count": c_sf},
                                {"field": "trajectory.range_deg", "from": 10, "to": 40, "count": ranges},
                                {"field": "controller.KP", "from": 500, "to": 2000, "count": 10}]}}
    with open(path, "w") as f:
        json.dump(study, f)
    return c_sf * ranges * 10


def run_overhead(famvr, study):
    """CPU seconds and peak RSS (KB) of one 1-thread sweep process."""
    out = tempfile.mkdtemp(prefix="famvr_bench_")
    try:
        child = subprocess.Popen([famvr, "sweep", "--study", study, "--out", out, "--threads", "1"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(child.pid, 0)  # this child's own usage (peak RSS too)
        if status != 0:
            raise RuntimeError(f"{famvr} sweep failed ({status})")
        return usage.ru_utime + usage.ru_stime, usage.ru_maxrss
    finally:
        shutil.rmtree(out, ignore_errors=True)


def sweep_overhead(famvr, previous, points, rounds):
    """Issue 33: CPU per point of a sweep of 10-sample lifts, this build against the previous main."""
    folder = tempfile.mkdtemp(prefix="famvr_overhead_")
    try:
        study = os.path.join(folder, "overhead.json")
        n = overhead_study(study, points, os.path.join(SOURCE, "data"))
        best = {}
        for _ in range(rounds):
            for key, binary in (("previous", previous), ("new", famvr)):
                cpu, rss = run_overhead(binary, study)
                if key not in best or cpu < best[key][0]:
                    best[key] = (cpu, rss)
        print(f"sweep overhead, {n} points of 10-sample lifts on 1 thread (whole process, best of {rounds}):")
        for key, label in (("previous", "previous main"), ("new", "this build")):
            cpu, rss = best[key]
            print(f"  {label:<28} {cpu:7.3f} CPU s   {1e6 * cpu / n:7.2f} us per point   peak RSS {rss / 1024:.1f} MB")
        print(f"  ratio previous / this: {best['previous'][0] / best['new'][0]:.2f} (goal: 10^5 points <= 1 CPU s)")
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--famvr", required=True, help="this build's famvr")
    parser.add_argument("--previous", help="the previous main's famvr (default: build it from --commit)")
    parser.add_argument("--commit", default="c0ae118", help="the previous main's commit (default c0ae118)")
    parser.add_argument("--build-dir", default=os.path.join(SOURCE, "build"), help="where to keep its build")
    parser.add_argument("--study", default=os.path.join(SOURCE, "studies-data", "fig11.json"))
    parser.add_argument("--previous-study",
                        help="the previous main's own copy of the study (default: the copy kept with its build, "
                             "else ../studies-data/ or ../studies/ next to the previous famvr's folder, "
                             "else --study)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--sweep-points", type=int, default=100000,
                        help="points of the sweep-overhead bench (issue 33; 0: skip it)")
    parser.add_argument("--only-sweep-overhead", action="store_true", help="run only the sweep-overhead bench")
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

    if args.sweep_points > 0:
        sweep_overhead(args.famvr, previous, args.sweep_points, args.rounds)
    if args.only_sweep_overhead:
        return 0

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
