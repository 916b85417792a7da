#!/usr/bin/env python3
"""Writes docs/measurements.md from a run of the benchmark programs (Python's stdlib only).

    measurements.py run --bench-dir DIR --source-dir SRC --work WORK --out PAGE
                        [--build-type T] [--sanitize S] [--compiler C] [--repetitions N]
                        [--allow-unoptimized]
    measurements.py render --work WORK --out PAGE

`run` (what `cmake --build build --target measurements` calls) runs remora_bench_sympy,
remora_bench, remora_bench_loop and remora_bench_campaign from DIR, each with
--benchmark_repetitions=N (default 5), interleaved, aggregates only, its JSON written to
WORK/<program>.json and its console output (the table, the `ratio ...` lines of
ratio_reporter.h, remora_bench's `ops ...` lines) to WORK/<program>.txt; it records the machine
(CPU model, cores, load average at the start and the end), the date, the build and the
duration in WORK/context.json, then renders. It refuses a Debug or sanitizer build (speed is
measured in an optimized build) unless --allow-unoptimized, and then the page says so.

`render` writes the page from WORK alone (the test measurements_page_from_benchmark_output
renders tests/bench/fixtures/measurements/). The page is written to PAGE.tmp and renamed: a
failed run leaves the old page whole.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time

# The programs, in the order they run, each with what it measures and a filter (None: all).
PROGRAMS = [
    ("remora_bench_sympy", "`dynamics` and `forward_dynamics` against the SymPy-generated C"),
    ("remora_bench", "the factored against the expanded form, the Newton–Euler oracle, float, "
                     "`remora-gen`"),
    ("remora_bench_loop", "the closed-loop step, S3 (60 s at 1 kHz) with and without its CSV, "
                          "the CSV's number text"),
    ("remora_bench_campaign", "a campaign's throughput: shard 1/20 of the 1000-draw S3 campaign "
                              "on 1 and 2 threads"),
    ("remora_bench_simd", "the model per draw: four draws one at a time against four in one AVX2 "
                          "batch"),
    ("remora_bench_simd_avx512", "the same with eight draws in one AVX-512 batch (nothing "
                                 "measured on a processor without AVX-512)"),
]
FLAGS = ["--benchmark_enable_random_interleaving=true", "--benchmark_report_aggregates_only=true"]

# The targets: (what, program, quantity, comparison, bound, unit, cpu). A quantity is
# ("time", benchmark) for the median time, ("counter", benchmark, name) for the median of a
# counter, ("ratio", [(slow, fast), ...]) for the smallest of the same-run ratios the program
# prints ("ratio slow / fast = x (CPU time: y)"). Each is judged on the wall time and, where cpu
# is True, on the CPU time too: a shared machine's load inflates the wall time more. Not where
# the CPU time misses part of the work (remora-gen runs as a child process, the CSV is formatted
# on a second thread) or is the target's own unit (runs per CPU-second).
TARGETS = [
    ("closed-loop step (exponential RK4 plant + controller)", "remora_bench_loop",
     ("time", "generated_closed_loop_step"), "<=", 500.0, "ns", True),
    ("S3, 60 s at 1 kHz, no time series", "remora_bench_loop",
     ("time", "generated_s3_60s"), "<=", 40.0, "ms", True),
    ("S3 with the CSV and the JSON", "remora_bench_loop",
     ("time", "generated_s3_60s_csv"), "<=", 45.0, "ms", False),
    ("output ≤ 10 % of the run: S3 with the CSV / without", "remora_bench_loop",
     ("ratio", [("generated_s3_60s_csv", "generated_s3_60s")]), "<=", 1.10, "×", False),
    ("`dynamics`: the best SymPy variant / Remora", "remora_bench_sympy",
     ("ratio", [("sympy_dynamics_angles", "generated_dynamics"),
                ("sympy_dynamics_hoisted", "generated_dynamics"),
                ("sympy_dynamics_basic", "generated_dynamics")]), ">=", 2.0, "×", True),
    ("`forward_dynamics`: the best SymPy variant + Eigen LLT / Remora", "remora_bench_sympy",
     ("ratio", [("sympy_llt_forward_dynamics_angles", "generated_forward_dynamics"),
                ("sympy_llt_forward_dynamics_hoisted", "generated_forward_dynamics"),
                ("sympy_llt_forward_dynamics_basic", "generated_forward_dynamics")]),
     ">=", 3.0, "×", True),
    ("campaign: S3 runs per CPU-second, 1 thread", "remora_bench_campaign",
     ("counter", "s3_campaign_1_thread", "runs_per_cpu_s"), ">=", 100.0, "runs/CPU-s", False),
    ("campaign: scaling, 2 threads / 1 thread (wall time)", "remora_bench_campaign",
     ("ratio", [("s3_campaign_1_thread", "s3_campaign_2_threads")]), ">=", 1.8, "×", False),
    ("campaign: the 1000-draw S3 campaign (3 controllers) on 2 threads, 20 × shard 1/20",
     "remora_bench_campaign", ("time", "s3_campaign_2_threads", 20.0), "<=", 20.0, "s", False),
    ("`remora-gen` on the seed vehicle, wall", "remora_bench",
     ("time", "generator_wall_time"), "<=", 300.0, "ms", False),
    ("`remora-gen` on 100 thrusters, wall", "remora_bench",
     ("time", "generator_thrusters/100"), "<=", 1000.0, "ms", False),
    ("`remora-gen` on 1000 thrusters, wall", "remora_bench",
     ("time", "generator_thrusters/1000"), "<=", 30000.0, "ms", False),
]

RATIO_LINE = re.compile(r"^ratio (\S+) / (\S+) = ([0-9.eE+-]+|inf|nan) \(CPU time: ([0-9.eE+-]+|inf|nan)\)$")
OPS_LINE = re.compile(r"^ops (\S+)\s+(\d+) factored,\s+(\d+) expanded \(after factoring\+CSE; "
                      r"\s*(\d+) and\s+(\d+) as trees\)$")
ANSI = re.compile(r"\x1b\[[0-9;]*m")  # the console reporter's colours
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
# What Google Benchmark appends to a run's name for its options (generated_s3_60s/real_time):
# the ratio lines and the targets name the benchmark without them.
OPTION_PART = re.compile(r"/(iterations|real_time|process_time|manual_time|min_time|repeats|threads)"
                         r"(:[^/]*)?")


def base_name(run_name):
    return OPTION_PART.sub("", run_name)


# --- reading a run ---------------------------------------------------------------------------

def read_program(work, program):
    """(benchmarks by run name and aggregate, ratios, ops lines, context) of one program's run, or
    None when it has no JSON in WORK."""
    path = os.path.join(work, program + ".json")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    runs = {}
    # in the order the program registers them (the interleaved repetitions come in any order)
    order = sorted(data.get("benchmarks", []),
                   key=lambda b: (b.get("family_index", 0), b.get("per_family_instance_index", 0)))
    for b in order:
        name = base_name(b.get("run_name", b["name"]))
        kind = b.get("aggregate_name", "") if b.get("run_type") == "aggregate" else "iteration"
        runs.setdefault(name, {})[kind] = b
    ratios, ops = {}, []
    text_path = os.path.join(work, program + ".txt")
    if os.path.exists(text_path):
        with open(text_path, encoding="utf-8") as f:
            for line in f:
                line = ANSI.sub("", line).rstrip("\n")
                m = RATIO_LINE.match(line)
                if m:
                    ratios[(m.group(1), m.group(2))] = (float(m.group(3)), float(m.group(4)))
                m = OPS_LINE.match(line)
                if m:
                    ops.append((m.group(1),) + tuple(int(m.group(i)) for i in range(2, 6)))
    return {"runs": runs, "ratios": ratios, "ops": ops, "context": data.get("context", {})}


def median(run):
    """The median aggregate of a benchmark (or its single run without repetitions)."""
    return run.get("median") or run.get("iteration")


def time_in(b, field, unit):
    return b[field] * UNIT_NS[b.get("time_unit", "ns")] / UNIT_NS[unit]


def measured(results, program, quantity, unit, cpu=False):
    """The measured value of a target's quantity (its CPU time's if cpu), with what it is, or
    (None, why)."""
    r = results.get(program)
    if r is None:
        return None, f"`{program}` did not run"
    if quantity[0] == "time":  # ("time", name) or ("time", name, factor): factor × the median
        b = median(r["runs"].get(quantity[1], {}))
        if b is None:
            return None, f"no `{quantity[1]}` in the run"
        factor = quantity[2] if len(quantity) > 2 else 1.0
        what = f"`{quantity[1]}`, median" + (f" × {factor:g}" if factor != 1.0 else "")
        return factor * time_in(b, "cpu_time" if cpu else "real_time", unit), what
    if quantity[0] == "counter":
        b = median(r["runs"].get(quantity[1], {}))
        if b is None or quantity[2] not in b:
            return None, f"no `{quantity[1]}` `{quantity[2]}` in the run"
        return float(b[quantity[2]]), f"`{quantity[1]}`, median `{quantity[2]}`"
    found = [(r["ratios"][p][1 if cpu else 0], p) for p in quantity[1] if p in r["ratios"]]
    if not found:
        return None, "no such ratio in the run's output"
    value, (slow, fast) = min(found)
    return value, f"`{slow} / {fast}`" + (" (the smallest)" if len(quantity[1]) > 1 else "")


def verdict(value, comparison, bound):
    """'met' or 'missed by X×', X the factor by which the value would have to change."""
    if value is None:
        return "not measured"
    if comparison == "<=":
        return "met" if value <= bound else f"missed by {value / bound:.2f}×"
    if value >= bound:
        return "met"
    return f"missed by {bound / value:.2f}×" if value > 0 else "missed"


# --- writing the page ------------------------------------------------------------------------

def number(x):
    """A measured value at 3 significant digits, without an exponent for the usual ranges."""
    if x is None:
        return "—"
    if x == 0 or 0.01 <= abs(x) < 1e6:
        digits = max(0, 2 - int(f"{abs(x):e}".split("e")[1])) if x != 0 else 0
        return f"{x:.{digits}f}"
    return f"{x:.3g}"


def best_unit(ns):
    for unit in ("s", "ms", "us"):
        if ns >= UNIT_NS[unit]:
            return unit
    return "ns"


def shown_time(b, field):
    unit = best_unit(b[field] * UNIT_NS[b.get("time_unit", "ns")])
    return f"{number(time_in(b, field, unit))} {unit.replace('us', 'µs')}"


COUNTERS_SKIPPED = {"name", "family_index", "per_family_instance_index", "run_name", "run_type",
                    "repetitions", "threads", "aggregate_name", "aggregate_unit", "iterations",
                    "real_time", "cpu_time", "time_unit", "repetition_index", "error_occurred",
                    "error_message"}


def program_section(program, what, r):
    lines = [f"## {program}", "", f"What it measures: {what}."]
    if r is None:
        return lines + ["", "Not run.", ""]
    lines += ["", "| benchmark | wall time (median) | CPU time (median) | spread (CV of wall time) "
              "| counters (median) |", "|---|---|---|---|---|"]
    for name, run in r["runs"].items():
        b = median(run)
        if b is None:
            continue
        if b.get("error_occurred"):
            lines.append(f"| `{name}` | error: {b.get('error_message', '')} | | | |")
            continue
        cv = run.get("cv")
        spread = f"{100.0 * cv['real_time']:.1f} %" if cv and cv.get("aggregate_unit") == "percentage" else "—"
        counters = ", ".join(f"`{k}` {number(float(v))}" for k, v in b.items()
                             if k not in COUNTERS_SKIPPED and isinstance(v, (int, float)))
        lines.append(f"| `{name}` | {shown_time(b, 'real_time')} | {shown_time(b, 'cpu_time')} | "
                     f"{spread} | {counters} |")
    if r["ratios"]:
        lines += ["", "Ratios of the medians in this run, as the program prints them "
                  "(`ratio slow / fast`):", "", "| ratio | wall time | CPU time |", "|---|---|---|"]
        for (slow, fast), (wall, cpu) in r["ratios"].items():
            lines.append(f"| `{slow}` / `{fast}` | {wall:.2f} | {cpu:.2f} |")
    if r["ops"]:
        lines += ["", "Operations of the generated functions of the seed vehicle (`kFunctionCosts`, "
                  "printed after the table: after factoring and CSE; in brackets as trees, every "
                  "shared subtree counted again):", "",
                  "| function | factored | expanded | factored / expanded |", "|---|---|---|---|"]
        for name, f, e, ft, et in r["ops"]:
            share = f"{f / e:.2f}" if e else "—"
            lines.append(f"| `{name}` | {f} ({ft}) | {e} ({et}) | {share} |")
    return lines + [""]


def render(work, out):
    with open(os.path.join(work, "context.json"), encoding="utf-8") as f:
        ctx = json.load(f)
    results = {p: read_program(work, p) for p, _ in PROGRAMS}
    lines = [
        "<!-- GENERATED FILE: do not edit by hand. Written by tests/bench/measurements.py through",
        "     `cmake --build build --target measurements`; run it again to re-measure. -->",
        "# Measurements",
        "",
        "Every number on this page was written by `tests/bench/measurements.py` from the JSON and "
        "the console output of one run of the benchmark programs (`cmake --build build --target "
        "measurements`); nothing here is edited by hand. What each benchmark measures, and how "
        "to profile it, is in [performance.md](performance.md). Times depend on the machine and "
        "on its load, which is recorded below; a ratio is of two medians of the same run, "
        "with the repetitions interleaved, so that a change of load falls on both.",
        "",
    ]
    if ctx.get("unoptimized"):
        lines += [f"**This run is of an unoptimized build ({ctx['unoptimized']}): its times are "
                  "not the project's.**", ""]
    load0, load1 = ctx.get("load_start"), ctx.get("load_end")
    lines += [
        "## The run",
        "",
        "| | |",
        "|---|---|",
        f"| date (UTC) | {ctx.get('date', '—')} |",
        f"| CPU | {ctx.get('cpu_model', '—')} |",
        f"| cores | {ctx.get('cores', '—')} |",
        f"| load average (1, 5, 15 min) at the start | {' / '.join(load0) if load0 else '—'} |",
        f"| load average at the end | {' / '.join(load1) if load1 else '—'} |",
        f"| build | {ctx.get('build_type') or '—'}, {ctx.get('compiler') or 'compiler not recorded'}"
        f"{', sanitizers ' + ctx['sanitize'] if ctx.get('sanitize') else ''} |",
        f"| repetitions | {ctx.get('repetitions', '—')} per benchmark, interleaved; aggregates only |",
        f"| duration | {ctx['duration_s']:.0f} s of wall time |" if "duration_s" in ctx
        else "| duration | — |",
        "",
        "The commands, from the source folder (the target runs them in this order):",
        "",
        "```sh",
    ]
    lines += ctx.get("commands", []) + ["```", ""]
    lines += ["## Targets", "",
              "Each target against this run's median: \"measured\" is of the wall time (what "
              "each program's `Time` column shows) or of the target's own quantity, \"in CPU "
              "time\" of the CPU time, which the load of a shared machine inflates less; a ratio "
              "is of two medians of the same run. \"missed by X×\" is the "
              "factor by which the measured value would have to change. \"—\": the CPU time does "
              "not apply (a child process, a second thread, or a target in CPU time already).", "",
              "| target | bound | measured | verdict | in CPU time | verdict | from |",
              "|---|---|---|---|---|---|---|"]
    for what, program, quantity, comparison, bound, unit, cpu in TARGETS:
        sign = "≤" if comparison == "<=" else "≥"
        space = "" if unit == "×" else " "
        cells = []
        for use_cpu in (False, True):
            if use_cpu and not cpu:
                cells += ["—", "—"]
                continue
            value, source = measured(results, program, quantity, unit, use_cpu)
            cells += [f"{number(value)}{space}{unit}" if value is not None else "—",
                      verdict(value, comparison, bound)]
        lines.append(f"| {what} | {sign} {bound:g}{space}{unit} | " + " | ".join(cells) +
                     f" | `{program}`: {source} |")
    lines += ["", "The instruction counts and the profile of a closed-loop step come from "
              "callgrind, not from this run: [performance.md](performance.md#profile-of-a-closed-loop-step) "
              "gives the commands.", ""]
    for program, what in PROGRAMS:
        lines += program_section(program, what, results[program])
    text = "\n".join(lines).rstrip("\n") + "\n"
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)


# --- running the benchmarks ------------------------------------------------------------------

def cpu_model():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load_average():
    try:
        with open("/proc/loadavg", encoding="utf-8") as f:
            return f.read().split()[:3]
    except OSError:
        return [f"{x:.2f}" for x in os.getloadavg()]


def shown_path(path, source_dir):
    """A path as the page shows it: relative to the source folder, or BUILD/… outside it."""
    rel = os.path.relpath(path, source_dir)
    return rel if not rel.startswith("..") else "BUILD/" + os.path.basename(path)


def run(args):
    unoptimized = ""
    if args.build_type.lower() in ("debug", "") or args.sanitize:
        unoptimized = f"build type {args.build_type or 'none'}" + \
            (f", sanitizers {args.sanitize}" if args.sanitize else "")
        if not args.allow_unoptimized:
            sys.exit(f"measurements.py: refusing to measure an unoptimized build ({unoptimized}): "
                     "configure a Release build (cmake -DCMAKE_BUILD_TYPE=Release, no "
                     "REMORA_SANITIZE), or pass --allow-unoptimized")
    os.makedirs(args.work, exist_ok=True)
    for p, _ in PROGRAMS:
        for ext in (".json", ".txt"):
            if os.path.exists(os.path.join(args.work, p + ext)):
                os.remove(os.path.join(args.work, p + ext))
    flags = [f"--benchmark_repetitions={args.repetitions}"] + FLAGS
    ctx = {"date": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "cpu_model": cpu_model(),
           "cores": os.cpu_count(), "load_start": load_average(), "build_type": args.build_type,
           "compiler": args.compiler, "sanitize": args.sanitize, "repetitions": args.repetitions,
           "unoptimized": unoptimized, "commands": []}
    work = shown_path(args.work, args.source_dir)
    ctx["commands"].append("R='" + " ".join(flags) + "'")
    start = time.monotonic()
    for program, _ in PROGRAMS:
        exe = os.path.join(args.bench_dir, program)
        json_out = os.path.join(args.work, program + ".json")
        cmd = [exe] + flags + [f"--benchmark_out={json_out}", "--benchmark_out_format=json"]
        ctx["commands"].append(f"./{shown_path(exe, args.source_dir)} $R --benchmark_out={work}/"
                               f"{program}.json --benchmark_out_format=json > {work}/{program}.txt")
        print(f"measurements: {program} ...", flush=True)
        t0 = time.monotonic()
        with open(os.path.join(args.work, program + ".txt"), "w", encoding="utf-8") as console:
            status = subprocess.run(cmd, stdout=console, cwd=args.work).returncode
        if status != 0:
            sys.exit(f"measurements.py: {program} failed (exit status {status}); "
                     f"{args.out} is unchanged")
        print(f"measurements: {program} done in {time.monotonic() - t0:.0f} s", flush=True)
    ctx["duration_s"] = time.monotonic() - start
    ctx["load_end"] = load_average()
    ctx["commands"].append(f"python3 tests/bench/measurements.py render --work {work} "
                           "--out docs/measurements.md")
    with open(os.path.join(args.work, "context.json"), "w", encoding="utf-8") as f:
        json.dump(ctx, f, indent=1)
    render(args.work, args.out)
    print(f"measurements: wrote {args.out} ({ctx['duration_s']:.0f} s)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the benchmarks, then render")
    r.add_argument("--bench-dir", required=True)
    r.add_argument("--source-dir", required=True)
    r.add_argument("--work", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--build-type", default="")
    r.add_argument("--sanitize", default="")
    r.add_argument("--compiler", default="")
    r.add_argument("--repetitions", type=int, default=5)
    r.add_argument("--allow-unoptimized", action="store_true")
    g = sub.add_parser("render", help="write the page from a run's files")
    g.add_argument("--work", required=True)
    g.add_argument("--out", required=True)
    args = parser.parse_args()
    if args.command == "run":
        run(args)
    else:
        render(args.work, args.out)


if __name__ == "__main__":
    main()
