# The drake-manip command line: list, run and demo the chapter's figures.
"""Command line interface (``drake-manip`` and ``python -m drake_manip``)."""

from __future__ import annotations

import argparse
import sys

__all__ = ["main"]


def _demo(args) -> int:
    from .figures import all_figures
    from .figures.runner import run_figure

    rows = []
    for fig in all_figures():
        out = run_figure(fig, args.out)
        for c in out.run.comparisons:
            rows.append((fig.number, c.quantity, c.predicted, c.measured, c.agrees))
    print(f"{'figure':<10} {'quantity':<48} {'predicted':>12} {'measured':>12}  ok")
    for number, q, p, m, ok in rows:
        print(f"{number:<10} {q:<48} {p:>12.6g} {m:>12.6g}  {'yes' if ok else 'NO'}")
    return 0 if all(r[-1] for r in rows) else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="drake-manip", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run every figure and print the prediction table")
    demo.add_argument("--out", default="out")
    args = parser.parse_args(argv)
    if args.command == "demo":
        return _demo(args)
    return 2


if __name__ == "__main__":
    sys.exit(main())
