"""Recomputes a campaign's summary.json from its runs.csv, independently of Remora (Python's
standard library only), and fails when any statistic differs: completion and its Wilson
interval, each indicator's mean, std, median, p5, p95 and worst over completed runs, the margin
prediction table, and the paired mean differences.

    python3 tests/campaign_check.py CAMPAIGN_DIR
"""
import csv
import json
import math
import sys


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def quantile(sorted_values, q):  # linear interpolation, as numpy.percentile's default
    position = q * (len(sorted_values) - 1)
    below = math.floor(position)
    above = min(below + 1, len(sorted_values) - 1)
    return sorted_values[below] + (position - below) * (sorted_values[above] - sorted_values[below])


def wilson(successes, n, z=1.959963984540054):
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def main(folder):
    rows = list(csv.DictReader(open(f"{folder}/runs.csv", newline="")))
    summary = json.load(open(f"{folder}/summary.json"))
    failures = []

    def label(r):
        if r["mode"] == "uniform":
            return "uniform+" if int(r["sign"]) > 0 else "uniform-"
        return r["mode"]

    for g in summary["groups"]:
        group = [r for r in rows if label(r) == g["mode"] and r["controller"] == g["controller"]]
        done = [r for r in group if r["outcome"] == "completed"]
        name = f'{g["mode"]}/{g["controller"]}'
        if g["runs"] != len(group) or g["completed"] != len(done):
            failures.append(f"{name}: runs {g['runs']}/{len(group)}, completed {g['completed']}/{len(done)}")
        low, high = wilson(len(done), len(group))
        if not (close(low, g["completion_rate_wilson95"][0]) and close(high, g["completion_rate_wilson95"][1])):
            failures.append(f"{name}: Wilson interval {g['completion_rate_wilson95']} != {(low, high)}")
        table = {(p, d): 0 for p in (0, 1) for d in (0, 1)}
        for r in group:
            table[(int(r["predicted_divergence"]), int(r["outcome"] != "completed"))] += 1
        m = g["margin_prediction"]
        expected = {"predicted_diverge_and_diverged": table[(1, 1)],
                    "predicted_diverge_but_completed": table[(1, 0)],
                    "predicted_stable_but_diverged": table[(0, 1)],
                    "predicted_stable_and_completed": table[(0, 0)]}
        for key, value in expected.items():
            if m[key] != value:
                failures.append(f"{name}: {key} {m[key]} != {value}")
        for indicator, stats in g["indicators"].items():
            values = sorted(float(r[indicator]) for r in done)
            if not values:
                continue
            n = len(values)
            mean = sum(values) / n
            std = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
            mine = {"n": n, "mean": mean, "std": std, "median": quantile(values, 0.5),
                    "p5": quantile(values, 0.05), "p95": quantile(values, 0.95), "worst": values[-1]}
            for key, value in mine.items():
                if not close(stats[key], value):
                    failures.append(f"{name}: {indicator}.{key} {stats[key]} != {value}")
    for p in summary["paired"]:
        other = p["difference"].split("-")[1]
        by_run = {}
        for r in rows:
            if label(r) == p["mode"]:
                by_run.setdefault((r["run"], r["sign"]), {})[r["controller"]] = r
        controllers = {r["controller"] for r in rows}
        for indicator, stats in p["indicators"].items():
            d = [float(c["asmc"][indicator]) - float(c[other][indicator])
                 for c in by_run.values()
                 if len(c) == len(controllers) and all(r["outcome"] == "completed" for r in c.values())]
            if p["pairs"] != len(d):
                failures.append(f"paired {p['difference']}: {p['pairs']} pairs != {len(d)}")
            if d and not close(stats["mean"], sum(d) / len(d)):
                failures.append(f"paired {p['difference']} {indicator}: mean {stats['mean']} != {sum(d) / len(d)}")
            if d and not (stats["bootstrap95"][0] <= stats["mean"] <= stats["bootstrap95"][1]):
                failures.append(f"paired {p['difference']} {indicator}: mean outside its interval")
    if failures:
        print("\n".join(failures))
        return 1
    print(f"{folder}: summary.json agrees with runs.csv ({len(rows)} rows, {len(summary['groups'])} groups)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
