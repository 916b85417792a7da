#!/usr/bin/env python3
"""Instructions per iteration of each benchmark of remora_bench_sympy, from a callgrind profile
(load-independent, unlike the times). For each benchmark function B that calls the function F it
measures: (instructions executed in B and its callees) / (calls of F from B).

    valgrind --tool=callgrind --callgrind-out-file=/tmp/sympy.cg \\
        ./build/tests/bench/remora_bench_sympy --benchmark_min_time=0.05
    python3 tests/bench/callgrind_per_call.py /tmp/sympy.cg

Reads callgrind's format (https://valgrind.org/docs/manual/cl-format.html) with name compression;
the first event is taken (Ir, instructions, by default).
"""
import re
import sys
from collections import defaultdict

# (benchmark, function it calls once per iteration), as the names appear in the profile.
PAIRS = [
    ("generated_dynamics", "remora::micro_auv::dynamics<double>"),
    ("sympy_dynamics_angles", "micro_auv_sympy_dynamics_angles"),
    ("sympy_dynamics_hoisted", "micro_auv_sympy_dynamics_hoisted"),
    ("sympy_dynamics_basic", "micro_auv_sympy_dynamics_basic"),
    ("generated_forward_dynamics", "remora::micro_auv::forward_dynamics<double>"),
    ("sympy_llt_forward_dynamics_angles", "micro_auv_sympy_dynamics_angles"),
    ("sympy_llt_forward_dynamics_hoisted", "micro_auv_sympy_dynamics_hoisted"),
    ("sympy_llt_forward_dynamics_basic", "micro_auv_sympy_dynamics_basic"),
]


def parse(path):
    """Inclusive cost of every function (over all its calls) and calls[caller][callee]."""
    names = {}
    inclusive = defaultdict(int)
    calls = defaultdict(lambda: defaultdict(int))
    fn = cfn = None
    pending_calls = None

    def name_of(spec):
        m = re.match(r"\((\d+)\)(?:\s+(.*))?$", spec)
        if not m:
            return spec
        if m.group(2):
            names[m.group(1)] = m.group(2)
        return names[m.group(1)]

    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("fn="):
                fn = name_of(line[3:])
            elif line.startswith("cfn="):
                cfn = name_of(line[4:])
            elif line.startswith("calls="):
                pending_calls = int(line[6:].split()[0])
            elif line and (line[0].isdigit() or line[0] in "+-*"):
                fields = line.split()
                cost = int(fields[1]) if len(fields) > 1 else 0
                if pending_calls is not None:
                    calls[fn][cfn] += pending_calls
                    inclusive[cfn] += cost
                    pending_calls = None
    return inclusive, calls


def calls_below(calls, roots, callee, depth=3):
    """Calls of `callee` from `roots` or from the functions they call (down to `depth` levels;
    the benchmark's loop may sit in a helper template of the benchmark function)."""
    total, frontier, seen = 0, list(roots), set(roots)
    for _ in range(depth):
        following = []
        for c in frontier:
            for target, count in calls[c].items():
                if short(target) == callee:
                    total += count
                elif target not in seen:
                    seen.add(target)
                    following.append(target)
        if total:
            return total
        frontier = following
    return total


def short(name):
    """The function's name without namespace, arguments or return type."""
    base = name.replace("(anonymous namespace)::", "").split("(")[0]
    return base.split(" ")[-1]


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    inclusive, calls = parse(sys.argv[1])
    by_short = defaultdict(list)
    for full in set(inclusive) | set(calls):
        by_short[short(full)].append(full)
    rows = {}
    for bench, callee in PAIRS:
        callers = by_short.get(bench, [])
        total_cost = sum(inclusive[c] for c in callers)
        n = calls_below(calls, callers, callee)
        if n:
            rows[bench] = total_cost / n
            print(f"{bench:40s} {rows[bench]:8.0f} instructions per iteration ({n} iterations)")
    for fast, slow in [(p, s) for p, s in [("generated_dynamics", b) for b, _ in PAIRS[1:4]]
                       + [("generated_forward_dynamics", b) for b, _ in PAIRS[5:]]]:
        if fast in rows and slow in rows:
            print(f"ratio {slow} / {fast} = {rows[slow] / rows[fast]:.2f} (instructions)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
