#!/usr/bin/env python3
"""Fig 7.20: two arms moving one object, controlled in the object's operational space.

Writes out/fig7_20/: diagram.dot, diagram.svg, response.png, the logs (.npz), replay.html
(a Meshcat replay of the two arms moving the bar, viewable offline) and summary.json, and
prints the predictions (each axis's unit-mass error dynamics, no internal force) beside the
measurements.

Options as for `drake-manip run fig7_20` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_20", *sys.argv[1:]]))
