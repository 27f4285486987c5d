# Time of `drake-manip list` and a short `run` as whole processes against importing Drake's MultibodyPlant.
"""The start-up benchmark of the command line.

Each repetition runs, as separate processes and in a shuffled order,
``python -c "import pydrake.multibody.plant"`` (the reference),
``python -m drake_manip list`` and ``python -m drake_manip run fig7_09
--duration 3``.  The ratio of each command's time to the reference of the
same repetition is the measurement (median and quartiles over the
repetitions), against :data:`TARGETS`.  One more process measures where the
time of ``run`` goes.  The timed processes keep Python's bytecode cache (a
``PYTHONDONTWRITEBYTECODE`` of the calling shell is dropped): the untimed warm-up
writes it, as a user's first run does.

Usage::

    python -m benchmarks.startup_timing                      # 5 repetitions, RESULTS.md section
    python -m benchmarks.startup_timing --repetitions 3 --out /tmp/bench
    python -m benchmarks.startup_timing --render-only         # the section again from its JSON

Writes ``startup_timing.json`` and the section between the
``<!-- startup timing -->`` markers of ``RESULTS.md`` in the output directory.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .diagram_timing import REFERENCE, _env, _summary, _timed

__all__ = ["COMMANDS", "TARGETS", "main", "measure", "phases", "render_section", "write_section"]

HERE = Path(__file__).resolve().parent
COMMANDS = {"list": ["list"], "run fig7_09 --duration 3": ["run", "fig7_09", "--duration", "3",
                                                          "--out", "out"]}
TARGETS = {"list": 1.5, "run fig7_09 --duration 3": 3.0}
"""Largest accepted ratio (command) / (import pydrake.multibody.plant)."""
BEGIN, END = "<!-- startup timing: begin -->", "<!-- startup timing: end -->"

_PHASES = r"""
import json, os, time
from pathlib import Path
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as run does
t0 = time.perf_counter()
from drake_manip.output.plot_worker import PlotWorker
worker = PlotWorker.start()
t1 = time.perf_counter()
import pydrake.multibody.plant
t2 = time.perf_counter()
import drake_manip
from drake_manip.cli import main
t3 = time.perf_counter()
from drake_manip.figures import get_figure
figure = get_figure("fig7_09")
t4 = time.perf_counter()
run = figure.run(3.0)
t5 = time.perf_counter()
from drake_manip.figures.runner import write_figure
t6 = time.perf_counter()
write_figure(figure, run, Path(OUT) / figure.name, analysis=False, plot_worker=worker)
t7 = time.perf_counter()
worker.close()
from drake_manip.output.plot_worker import draw_png
t8 = time.perf_counter()
draw_png(run.plot, Path(OUT) / "here.png", title="Fig 7.9")
t9 = time.perf_counter()
print(json.dumps({"fork the plot worker (it imports matplotlib meanwhile)": t1 - t0,
                  "import pydrake.multibody.plant": t2 - t1,
                  "import drake_manip and its command line": t3 - t2,
                  "import the figure's module (get_figure)": t4 - t3,
                  "build and simulate (figure.run)": t5 - t4,
                  "import the writer (figures.runner)": t6 - t5,
                  "write diagram, logs, summary; wait for the worker's plot (write_figure, as run does)": t7 - t6,
                  "not in run: import matplotlib and draw the plot in this process": t9 - t8}))
"""


def measure(repetitions: int = 5, seed: int = 0) -> dict:
    """Times the reference and each command, paired per repetition (one untimed warm-up first)."""
    if repetitions < 1:
        raise ValueError(f"repetitions must be at least 1, got {repetitions!r}")
    rng = random.Random(seed)
    commands = {"reference": REFERENCE}
    commands.update({n: [sys.executable, "-m", "drake_manip", *a] for n, a in COMMANDS.items()})
    seconds = {name: [] for name in commands}
    with tempfile.TemporaryDirectory() as cwd:
        for command in commands.values():
            _timed(command, cwd)
        for _ in range(repetitions):
            order = list(commands)
            rng.shuffle(order)
            for name in order:
                seconds[name].append(_timed(commands[name], cwd))
    ratios = {n: [t / r for t, r in zip(seconds[n], seconds["reference"])] for n in COMMANDS}
    return dict(repetitions=repetitions, seconds={n: _summary(v) for n, v in seconds.items()},
                ratios={n: _summary(v) for n, v in ratios.items()}, load=list(os.getloadavg()))


def phases() -> dict:
    """Seconds of each phase of ``run fig7_09 --duration 3``, measured inside one process."""
    with tempfile.TemporaryDirectory() as out:
        text = subprocess.run([sys.executable, "-c", f"OUT = {out!r}\n" + _PHASES], env=_env(),
                              check=True, capture_output=True, text=True).stdout
    return json.loads(text.strip().splitlines()[-1])


def render_section(results: dict) -> str:
    """The RESULTS.md section of a run."""
    lines = [BEGIN, "## Start-up of the command line (issue 15)", "",
             f"`python -m benchmarks.startup_timing`, {results['finished']}, "
             f"{results['timing']['repetitions']} repetitions, load average before "
             f"{', '.join(f'{x:.2f}' for x in results['load_before'])}. Each repetition runs every "
             "command as its own process in a shuffled order; a ratio divides a command's time by "
             "the reference `python -c \"import pydrake.multibody.plant\"` of the same repetition. "
             "Python's bytecode cache is on, as on a user's machine (one untimed warm-up run of "
             "each command first).", "",
             "| command | seconds, median (q1-q3) | ratio to the reference, median (q1-q3) | target | met |",
             "|---|---|---|---|---|"]
    s, r = results["timing"]["seconds"], results["timing"]["ratios"]
    ref = s["reference"]
    lines.append(f"| `python -c \"import pydrake.multibody.plant\"` | {ref['median']:.2f} "
                 f"({ref['q1']:.2f}-{ref['q3']:.2f}) | 1 | | |")
    for name, ratio in r.items():
        met = "met" if ratio["median"] <= TARGETS[name] else "NOT met"
        lines.append(f"| `drake-manip {name}` | {s[name]['median']:.2f} "
                     f"({s[name]['q1']:.2f}-{s[name]['q3']:.2f}) | {ratio['median']:.2f} "
                     f"({ratio['q1']:.2f}-{ratio['q3']:.2f}) | <= {TARGETS[name]:g} | {met} |")
    lines += ["", "Where the time of `drake-manip run fig7_09 --duration 3` goes (one process and "
              "the plot worker it forks first, which imports matplotlib while the process imports "
              "Drake and simulates, then draws response.png; the last row is the work the worker "
              "takes off the command's path):", "",
              "| phase | seconds |", "|---|---|"]
    lines += [f"| {k} | {v:.3f} |" for k, v in results["phases"].items()]
    phases = results["phases"]
    reference = phases.get("import pydrake.multibody.plant")
    if reference:
        big = sorted(((v / reference, k) for k, v in phases.items()
                      if k != "import pydrake.multibody.plant" and v > reference), reverse=True)
        if big:
            lines += ["", "Phases longer than the reference import: " + "; ".join(
                f"{k}, {r:.1f} times it" for r, k in big) + "."]
    lines += ["", END]
    return "\n".join(lines)


def write_section(path: Path, section: str):
    """Replaces the text between this benchmark's markers in ``path`` (appends it if absent).

    Args:
        path: RESULTS.md.
        section: The text from :func:`render_section`, markers included.
    """
    from drake_manip._files import atomic_write_text

    text = path.read_text() if path.is_file() else ""
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END):]
    else:
        text = text.rstrip() + "\n\n" + section + "\n"
    atomic_write_text(path, text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.startup_timing",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--out", default=str(HERE), help="folder of RESULTS.md (default: benchmarks/)")
    parser.add_argument("--render-only", action="store_true",
                        help="rewrite the RESULTS.md section from startup_timing.json")
    args = parser.parse_args(argv)
    out = Path(args.out)
    if args.render_only:
        results = json.loads((out / "startup_timing.json").read_text())
    else:
        load_before = list(os.getloadavg())
        results = dict(timing=measure(args.repetitions), phases=phases(), load_before=load_before,
                       finished=time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()))
        out.mkdir(parents=True, exist_ok=True)
        (out / "startup_timing.json").write_text(json.dumps(results, indent=2) + "\n")
    write_section(out / "RESULTS.md", render_section(results))
    print(render_section(results))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
