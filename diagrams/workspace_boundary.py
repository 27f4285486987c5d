#!/usr/bin/env python3
"""Operational space control at the workspace boundary: the 7-DOF arm driven 5 cm past its reach.

Writes out/workspace_boundary/: diagram.dot, diagram.svg, response.png, the logs (.npz),
replay.html (a Meshcat replay of the handled run, viewable offline) and summary.json, and
prints the targets beside the measurements (with and without the singularity handling).

Options as for `drake-manip run workspace_boundary` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "workspace_boundary", *sys.argv[1:]]))
