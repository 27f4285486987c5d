#!/usr/bin/env python3
"""Fig 7.5-7.8: passive mass-spring(-damper) responses, the text's example m = 2, b = 4.8, k = 8.

Writes out/fig7_05/: diagram.dot, diagram.svg, response.png, the logs (.npz) and
summary.json, and prints the chapter's predictions beside the measurements.

Options as for `drake-manip run fig7_05` (--duration, --out, --csv and the figure's own).
"""

import sys

from drake_manip.cli import main

if __name__ == "__main__":
    sys.exit(main(["run", "fig7_05", *sys.argv[1:]]))
