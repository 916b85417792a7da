#!/usr/bin/env python3
"""Measures the damping feed-forwards (controller.damping_feedforward) against the paper's law:
completion over per-parameter draws of S1b, S2 and S3, and int|sigma| dt on the nominal plant
(no parameter draw) of S1a, S2 and S3, for each controller. Prints the Markdown tables, or
writes them as the page docs/damping-feedforward.md with --out:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/damping_feedforward_study.py \\
        --draws 1000 --out docs/damping-feedforward.md
"""
import argparse
import os
import tempfile

import remora

FORMS = ("nominal", "guaranteed", "passive", "reference", "saturated")
CONTROLLERS = ("asmc", "smc", "pd")


def with_form(scenario, form, folder):
    """A copy of a built-in scenario file whose controller feeds forward `form`."""
    text = open(remora.scenario_path(scenario), encoding="utf-8").read()
    anchor = "\n  kind: asmc\n"
    if anchor not in text:
        raise SystemExit(f"{scenario}: no 'kind: asmc' line to add the form after")
    path = os.path.join(folder, f"{scenario}_{form}.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text.replace(anchor, anchor + f"  damping_feedforward: {form}\n", 1))
    return path


def completion_table(draws, seed, jobs):
    """{(scenario, controller, form): (completed, runs)} over `draws` per-parameter draws."""
    rates = {}
    with tempfile.TemporaryDirectory(prefix="remora-feedforward-") as tmp:
        for scenario in ("S1b", "S2", "S3"):
            for form in FORMS:
                _, summary = remora.campaign(with_form(scenario, form, tmp), runs=draws,
                                             uncertainty="per_parameter", seed=seed, jobs=jobs)
                for g in summary["groups"]:
                    rates[(scenario, g["controller"], form)] = (g["completed"], g["runs"])
    return rates


def nominal_table():
    """{(scenario, controller, form): int|sigma| dt} on the nominal plant."""
    values = {}
    for scenario in ("S1a", "S2", "S3"):
        for c in CONTROLLERS:
            for form in FORMS:
                _, summary = remora.run(scenario, controller={"kind": c,
                                                              "damping_feedforward": form},
                                        uncertainty={"enabled": False})
                values[(scenario, c, form)] = summary["indicators"]["int_sigma_norm_dt"]
    return values


def header():
    return ["| scenario | controller | " + " | ".join(FORMS) + " |",
            "|---|---|" + "---|" * len(FORMS)]


def tables(draws, seed, rates, values):
    """The two Markdown tables and, per form, the runs it completed over all the draws."""
    lines = [f"Completion over {draws} per-parameter draws (seed {seed}):", ""] + header()
    for scenario in ("S1b", "S2", "S3"):
        for c in CONTROLLERS:
            cells = [f"{100.0 * rates[(scenario, c, f)][0] / rates[(scenario, c, f)][1]:.1f} %"
                     for f in FORMS]
            lines.append(f"| {scenario} | {c} | " + " | ".join(cells) + " |")
    lines += ["", "int|sigma| dt on the nominal plant (no parameter draw), and its ratio to the "
              "paper's law (nominal):", ""] + header()
    for scenario in ("S1a", "S2", "S3"):
        for c in CONTROLLERS:
            paper = values[(scenario, c, "nominal")]
            cells = [f"{values[(scenario, c, f)]:.4g}" +
                     ("" if f == "nominal" else f" ({values[(scenario, c, f)] / paper:.2f})")
                     for f in FORMS]
            lines.append(f"| {scenario} | {c} | " + " | ".join(cells) + " |")
    lines += ["", "Runs completed over every scenario and controller of the first table:", "",
              "| form | completed | runs | lost |", "|---|---|---|---|"]
    for f in FORMS:
        done = sum(v[0] for k, v in rates.items() if k[2] == f)
        runs = sum(v[1] for k, v in rates.items() if k[2] == f)
        lines.append(f"| {f} | {done} | {runs} | {runs - done} |")
    return lines


def page(args, lines):
    """The Markdown page --out writes: generated, with the command that writes it again."""
    command = ("PYTHONPATH=build/python /usr/bin/python3 examples/python/damping_feedforward_study.py "
               f"--draws {args.draws} --seed {args.seed} --out docs/damping-feedforward.md")
    return "\n".join([
        "<!-- GENERATED FILE: do not edit by hand. Written by "
        "examples/python/damping_feedforward_study.py; run it again to recompute. -->",
        "# The damping feed-forwards, measured", "",
        "Every form of `controller.damping_feedforward` on the same draws and seeds: completion "
        "over the per-parameter draws of S1b, S2 and S3, and ∫‖σ‖ dt on the nominal plant (the "
        "scenario with `uncertainty.enabled: false`, its current kept) of S1a, S2 and S3, for each "
        "controller. The forms and why they cannot blow up are in "
        "[campaign.md](campaign.md#damping-feed-forwards-that-cannot-blow-up). The draws and "
        "seeds are fixed: every machine computes the same page. Written by", "",
        "```sh", command, "```", ""] + lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=1000, help="per-parameter draws per scenario")
    parser.add_argument("--seed", type=int, default=2019, help="campaign seed")
    parser.add_argument("--jobs", type=int, default=0, help="worker threads (0: every core)")
    parser.add_argument("--out", help="write the tables as a Markdown page to this file "
                                      "(docs/damping-feedforward.md) instead of printing them")
    args = parser.parse_args()
    lines = tables(args.draws, args.seed, completion_table(args.draws, args.seed, args.jobs),
                   nominal_table())
    if not args.out:
        print("\n".join(lines))
        return
    folder = os.path.dirname(os.path.abspath(args.out))
    with tempfile.NamedTemporaryFile("w", encoding="utf-8", dir=folder, delete=False,
                                     prefix=".damping-feedforward-", suffix=".md") as f:
        f.write(page(args, lines))
    os.replace(f.name, args.out)


if __name__ == "__main__":
    main()
