#!/usr/bin/env python3
"""Fig 7.9: goal control of a mass with PD, against the closed form (7.22) and the design poles.

Writes out/fig7_09/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_09` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_09", *sys.argv[1:]]))
