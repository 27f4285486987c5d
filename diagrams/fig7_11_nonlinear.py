#!/usr/bin/env python3
"""Fig 7.11: a mass with viscous and Coulomb friction under f = m^ f' + b^(x').

Writes out/fig7_11/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_11` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_11", *sys.argv[1:]]))
