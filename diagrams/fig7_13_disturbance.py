#!/usr/bin/env python3
"""Fig 7.13: disturbance rejection, steady-state error f_dist / k_p (7.41).

Writes out/fig7_13/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_13` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_13", *sys.argv[1:]]))
