#!/usr/bin/env python3
"""Fig 7.28: hybrid position/force control, pressing on a wall while sliding along it.

Writes out/fig7_28/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the predictions (steady normal force, tangential error) beside
the measurements.

Options as for `drake-manip run fig7_28` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_28", *sys.argv[1:]]))
