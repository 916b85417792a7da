#!/usr/bin/env python3
"""Instructions per closed-loop step of S3, by part, from a callgrind profile of the benchmark
generated_s3_60s (one 60 s run at 1 kHz: 60 000 steps), built with line tables (-g) so that
inlined code keeps its function's name. Prints a Markdown table: each part's instructions
(inclusive: with what it calls) per step and its share of the run.

    cmake -S . -B build-prof -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g
    ninja -C build-prof remora_bench_loop
    valgrind --tool=callgrind --callgrind-out-file=/tmp/s3.cg \\
        ./build-prof/tests/bench/remora_bench_loop --benchmark_filter='^generated_s3_60s/' \\
        --benchmark_min_time=1x
    python3 tests/bench/step_profile.py /tmp/s3.cg

A part is the largest inclusive cost among callgrind_annotate's rows whose function matches
its pattern (a function inlined into several callers has a row per caller's file: the largest
is the function itself); libm's sincos, which calls nothing, is the sum of its rows (one per
source file of glibc its code came from). Parts overlap where one calls another (the plant's step holds the
forward dynamics); the indented rows are inside the row above them.
"""
import re
import subprocess
import sys

STEPS = 60_000
# (label, pattern on the function's name, indent); a leaf (libm's sincos, which calls nothing)
# is the sum of its rows, one per source file its code came from.
LEAVES = {"__sincos"}
PARTS = [
    ("whole run (run_closed_loop)", r"run_closed_loop<", 0),
    ("plant step (exponential RK4, 4 stages)", r"Plant<[^>]*>::step\b", 1),
    ("forward_dynamics arithmetic (4 calls)", r"forward_dynamics<double>\(.*EulerTrig", 2),
    ("attitude_frame (step's end; sines and cosines)", r"^(remora::)?attitude_frame\(", 2),
    ("sincos, all callers (12 per step)", "__sincos", 1),
    ("controller update (eqs. 38-47)", r"SlidingModeController<[^>]*>::update\(", 1),
    ("inverse_dynamics (eq. 43)", r"inverse_dynamics<double>\(.*EulerTrig", 2),
    ("divergence prediction: escape rays (once per run)", r"escape_rays<", 1),
    ("LOS guidance", r"LosGuidance::update\(", 1),
    ("distance to the route (indicator)", r"LosGuidance::distance_to_route", 1),
    ("current (Gauss-Markov)", r"GaussMarkovCurrent::update\(", 1),
    ("indicators", r"Indicators::add\(", 1),
]


def rows(path):
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", "--auto=no", path],
                         check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([ \d.]+%\)\s+([^\s=][^:]*):(.*?)(?: \[[^\]]*\])?$", line)
        if m:
            yield int(m.group(1).replace(",", "")), m.group(3)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: step_profile.py CALLGRIND_OUT")
    found = list(rows(sys.argv[1]))
    run = max((n for n, f in found if re.search(PARTS[0][1], f)), default=0)
    if run == 0:
        sys.exit(f"{sys.argv[1]}: no run_closed_loop in the profile (was it generated_s3_60s?)")
    print("| part | instructions per step | share of the run |")
    print("|---|---|---|")
    for label, pattern, indent in PARTS:
        costs = [n for n, f in found if re.search(pattern, f.replace("remora::", ""))]
        n = sum(costs) if pattern.lstrip("^").strip("\\b") in LEAVES else max(costs, default=0)
        name = "&nbsp;&nbsp;" * indent + label
        print(f"| {name} | {n / STEPS:,.0f} | {100.0 * n / run:.1f} % |")


if __name__ == "__main__":
    main()
