#!/usr/bin/env python3
# Fig 7.19: joint-space dynamic control (computed torque), exact and with a wrong model (7.63-7.68).
"""Runs figure fig7_19 and prints the chapter's predictions beside the measurements.

Writes out/fig7_19/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_19` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_19", *sys.argv[1:]]))
