#!/usr/bin/env python3
# Fig 7.18: the coupling torques each joint's PD sees, against the scalar equations (7.54, 7.55).
"""Runs figure fig7_18 and prints the chapter's predictions beside the measurements.

Writes out/fig7_18/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_18` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_18", *sys.argv[1:]]))
