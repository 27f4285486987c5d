#!/usr/bin/env python3
# Fig 7.3: control with inverse kinematics, a straight end-effector line through Drake's InverseKinematics.
"""Runs figure fig7_03 and prints the chapter's predictions beside the measurements.

Writes out/fig7_03/: diagram.dot, diagram.svg, response.png, the logs (.npz) and summary.json.

Options as for `drake-manip run fig7_03` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_03", *sys.argv[1:]]))
