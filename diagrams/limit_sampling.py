#!/usr/bin/env python3
"""Section 7.4.1: a sampled servo, omega against omega_sampling / 5.

Writes out/limit_sampling/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.
"""

import argparse
import sys

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default: out)")
    parser.add_argument("--duration", type=float, help="simulated time [s]")
    parser.add_argument("--zeta", type=float, help="damping ratio zeta")
    parser.add_argument("--period", type=float, help="sampling period T [s]")
    args = parser.parse_args(argv)
    out = run_figure(get_figure("limit_sampling"), args.out, duration=args.duration, zeta=args.zeta, period=args.period)
    for c in out.run.comparisons:
        verdict = "agrees" if c.agrees else "DISAGREES"
        print(f"{c.quantity}: predicted {c.predicted:.6g} ({c.equation}), measured {c.measured:.6g}: {verdict}")
    print(f"wrote {out.files['svg'].parent}")
    return 0 if all(c.agrees for c in out.run.comparisons) else 1


if __name__ == "__main__":
    sys.exit(main())
