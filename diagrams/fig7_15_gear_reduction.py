#!/usr/bin/env python3
# Fig 7.15: gear reduction; PD gains designed with and without the reflected motor inertia (7.46-7.52).
"""Runs figure fig7_15 and prints the chapter's predictions beside the measurements.

Writes out/fig7_15/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_15` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_15", *sys.argv[1:]]))
