#!/usr/bin/env python3
"""Fig 7.14: the 1-DOF prismatic arm under a disturbance, PD then PID (7.42-7.45).

Writes out/fig7_14/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_14` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_14", *sys.argv[1:]]))
