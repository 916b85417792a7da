#!/usr/bin/env python3
"""Measures the damping feed-forwards (controller.damping_feedforward) against the paper's law:
completion over per-parameter draws of S1b, S2 and S3, and int|sigma| dt on the nominal plant
(no parameter draw) of S1a, S2 and S3, for each controller. Prints two Markdown tables
(docs/campaign.md, "Damping feed-forwards that cannot blow up", shows their output).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/damping_feedforward_study.py \\
        --draws 1000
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=1000, help="per-parameter draws per scenario")
    parser.add_argument("--seed", type=int, default=2019, help="campaign seed")
    parser.add_argument("--jobs", type=int, default=0, help="worker threads (0: every core)")
    args = parser.parse_args()

    print(f"Completion over {args.draws} per-parameter draws (seed {args.seed}):\n")
    print("| scenario | controller | " + " | ".join(FORMS) + " |")
    print("|---|---|" + "---|" * len(FORMS))
    with tempfile.TemporaryDirectory(prefix="remora-feedforward-") as tmp:
        for scenario in ("S1b", "S2", "S3"):
            rates = {}
            for form in FORMS:
                _, summary = remora.campaign(with_form(scenario, form, tmp), runs=args.draws,
                                             uncertainty="per_parameter", seed=args.seed,
                                             jobs=args.jobs)
                for g in summary["groups"]:
                    rates[(g["controller"], form)] = (g["completed"], g["runs"])
            for c in CONTROLLERS:
                cells = [f"{100.0 * rates[(c, f)][0] / rates[(c, f)][1]:.1f} %" for f in FORMS]
                print(f"| {scenario} | {c} | " + " | ".join(cells) + " |")

    print("\nint|sigma| dt on the nominal plant (no parameter draw), and its ratio to the "
          "paper's law (nominal):\n")
    print("| scenario | controller | " + " | ".join(FORMS) + " |")
    print("|---|---|" + "---|" * len(FORMS))
    for scenario in ("S1a", "S2", "S3"):
        for c in CONTROLLERS:
            values = {}
            for form in FORMS:
                _, summary = remora.run(scenario, controller={"kind": c,
                                                              "damping_feedforward": form},
                                        uncertainty={"enabled": False})
                values[form] = summary["indicators"]["int_sigma_norm_dt"]
            paper = values["nominal"]
            cells = [f"{values[f]:.4g}" + ("" if f == "nominal" else f" ({values[f] / paper:.2f})")
                     for f in FORMS]
            print(f"| {scenario} | {c} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
