#!/usr/bin/env python3
"""Runs the paper's scenario S1a (surge at 1 m/s, ASMC) through the `remora` Python module and
plots the adaptive gain K_11 and the surge velocity u against time (the paper's Figure 5) to a
PNG with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/paper_s1a.py --out s1a.png
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import remora  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="paper_s1a.png", help="PNG to write")
    parser.add_argument("--controller", default="asmc", choices=["asmc", "smc", "pd"])
    args = parser.parse_args()

    series, summary = remora.run("S1a", controller=args.controller)
    t = series["t"]
    fig, (gain, surge) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    gain.plot(t, series["K_1"], color="tab:red")
    gain.set_ylabel(f"$K_{{11}}$ [{remora.column_unit('K_1')}]")
    gain.set_title(f"S1a, {summary['controller']}: K_11 peak {summary['K11_peak']['value']:.3g} "
                   f"at {summary['K11_peak']['time']:.2f} s")
    surge.plot(t, series["u"], label="u")
    surge.plot(t, series["u_d"], "--", label="u_d")
    surge.set_ylabel(f"u [{remora.column_unit('u')}]")
    surge.set_xlabel("t [s]")
    surge.legend()
    for ax in (gain, surge):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out} ({len(t)} samples; completed: {summary['completed']})")


if __name__ == "__main__":
    main()
