#!/usr/bin/env python3
"""Section 7.4.1: a time delay in the loop, omega against omega_delay / 3.

Writes out/limit_delay/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run limit_delay` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "limit_delay", *sys.argv[1:]]))
