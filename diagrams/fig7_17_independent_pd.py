#!/usr/bin/env python3
# Fig 7.17: independent joint PD on the two-link and RP arms; stability, rest under gravity, coupled poles (7.56-7.62).
"""Runs figure fig7_17 and prints the chapter's predictions beside the measurements.

Writes out/fig7_17/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_17` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_17", *sys.argv[1:]]))
