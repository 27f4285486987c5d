#!/usr/bin/env python3
# Fig 7.4: resolved motion rate control (7.1, 7.2) against inverse kinematics and Drake's DifferentialInverseKinematicsIntegrator.
"""Runs figure fig7_04 and prints the chapter's predictions beside the measurements.

Writes out/fig7_04/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_04` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_04", *sys.argv[1:]]))
