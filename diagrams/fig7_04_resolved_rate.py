#!/usr/bin/env python3
# Fig 7.4: resolved motion rate control (7.1, 7.2) against inverse kinematics and Drake's DifferentialInverseKinematicsIntegrator.
"""Runs figure fig7_04 and prints the chapter's predictions beside the measurements.

Writes out/fig7_04/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.
"""

import argparse
import sys

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure

NAME = "fig7_04"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="out", help="output folder (default: out)")
    parser.add_argument("--duration", type=float, help="simulated time [s]")
    parser.add_argument("--omega", type=float, help="joint servo frequency [rad/s]")
    parser.add_argument("--zeta", type=float, help="joint servo damping ratio")
    args = parser.parse_args(argv)
    out = run_figure(get_figure(NAME), args.out, duration=args.duration, omega=args.omega,
                     zeta=args.zeta)
    for c in out.run.comparisons:
        print(f"{c.quantity}: predicted {c.predicted:.6g}, measured {c.measured:.6g}"
              f" ({'agrees' if c.agrees else 'DISAGREES'})")
    return 0 if all(c.agrees for c in out.run.comparisons) else 1


if __name__ == "__main__":
    sys.exit(main())
