#!/usr/bin/env python3
"""Fig 7.20: two arms moving one object, controlled in the object's operational space.

Writes out/fig7_20/: diagram.dot, diagram.svg, response.png, the logs (.npz), replay.html
(a Meshcat replay of the two arms moving the bar, viewable offline) and summary.json, and
prints the predictions (each axis's unit-mass error dynamics, no internal force) beside the
measurements.
"""

import argparse
import sys

from drake_manip.figures import get_figure
from drake_manip.figures.runner import run_figure


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default: out)")
    parser.add_argument("--duration", type=float, help="simulated time of each run [s]")
    parser.add_argument("--omega", type=float, help="the object's closed-loop frequency [rad/s]")
    args = parser.parse_args(argv)
    out = run_figure(get_figure("fig7_20"), args.out, duration=args.duration, omega=args.omega)
    for c in out.run.comparisons:
        verdict = "agrees" if c.agrees else "DISAGREES"
        print(f"{c.quantity}: predicted {c.predicted:.6g} ({c.equation}), measured {c.measured:.6g}: {verdict}")
    print(f"wrote {out.files['svg'].parent}")
    return 0 if all(c.agrees for c in out.run.comparisons) else 1


if __name__ == "__main__":
    sys.exit(main())
