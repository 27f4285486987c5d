#!/usr/bin/env python3
"""Fig 7.21: operational space dynamic control, F = Lambda^ F' + mu^ + p^, tau = J^T F (7.83-7.85).

Writes out/fig7_21/: diagram.dot, diagram.svg, response.png, the logs (.npz), replay.html
(a Meshcat replay of the 7-DOF circle, viewable offline) and summary.json, and prints the
chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_21` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_21", *sys.argv[1:]]))
