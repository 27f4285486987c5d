#!/usr/bin/env python3
"""Fig 7.12: trajectory tracking with acceleration feed-forward (7.35-7.37, 7.65).

Writes out/fig7_12/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_12` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_12", *sys.argv[1:]]))
