#!/usr/bin/env python3
"""Section 7.4.1: a sampled servo, omega against omega_sampling / 5.

Writes out/limit_sampling/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run limit_sampling` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "limit_sampling", *sys.argv[1:]]))
