#!/usr/bin/env python3
"""Fig 7.2: a spring-damper at the end effector through the Jacobian transpose (7.69-7.74).

Writes out/fig7_02/: diagram.dot, diagram.svg, response.png, the logs (.npz), replay.html
(a Meshcat replay of the 7-DOF run, viewable offline) and summary.json, and prints the
chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_02` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_02", *sys.argv[1:]]))
