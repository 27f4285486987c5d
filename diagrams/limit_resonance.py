#!/usr/bin/env python3
"""Section 7.4.1: a flexible joint, omega against omega_resonant / 2.

Writes out/limit_resonance/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run limit_resonance` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "limit_resonance", *sys.argv[1:]]))
