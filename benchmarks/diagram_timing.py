# Time of `drake-manip diagram FIG` as a whole process against importing Drake's MultibodyPlant.
"""The render-time benchmark of the control-structure pictures.

Each repetition runs, as separate processes and in a shuffled order,
``python -c "import pydrake.multibody.plant"`` (the reference: what any
Drake program pays before it does anything) and ``python -m drake_manip
diagram FIG --out FIG.svg`` for every figure timed.  The ratio of each
figure's time to the reference of the same repetition is the measurement;
the median and quartiles over the repetitions are reported, against the
target ratio of at most :data:`TARGET`.

One more process measures where the time of one ``diagram`` command goes
(importing drake_manip, loading the figure registry, building the Diagram,
laying out and rendering the picture).

Usage::

    python -m benchmarks.diagram_timing                       # 7 repetitions, RESULTS.md section
    python -m benchmarks.diagram_timing --repetitions 3 --out /tmp/bench
    python -m benchmarks.diagram_timing --render-only          # the section again from its JSON

Writes ``diagram_timing.json`` and the section between the
``<!-- diagram timing -->`` markers of ``RESULTS.md`` in the output directory.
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

import numpy as np

__all__ = ["FIGURES", "TARGET", "main", "measure", "phases", "render_section"]

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
TARGET = 2.0
"""Largest accepted ratio (diagram command) / (import pydrake.multibody.plant)."""
FIGURES = ("fig7_09", "fig7_19", "fig7_28")
"""A one-mass loop, a composite controller drawn expanded, the largest picture."""
REFERENCE = [sys.executable, "-c", "import pydrake.multibody.plant"]
BEGIN, END = "<!-- diagram timing: begin -->", "<!-- diagram timing: end -->"

_PHASES = r"""
import json, time
t0 = time.perf_counter()
import pydrake.multibody.plant
t1 = time.perf_counter()
import drake_manip
t2 = time.perf_counter()
from drake_manip.figures import get_figure
figure = get_figure(FIG)
t3 = time.perf_counter()
from drake_manip.output.export import figure_diagram
diagram = figure_diagram(figure)
t4 = time.perf_counter()
from drake_manip.output.graphviz import diagram_picture
diagram_picture(diagram, "svg")
t5 = time.perf_counter()
print(json.dumps({"import pydrake.multibody.plant": t1 - t0, "import drake_manip (the rest)": t2 - t1,
                  "load the figure registry": t3 - t2, "build the Diagram": t4 - t3,
                  "lay out and render the SVG": t5 - t4}))
"""


def _env():
    """The timed commands' environment: this checkout first on the path, and Python's bytecode
    cache as a user's Python keeps it (a PYTHONDONTWRITEBYTECODE of the calling shell would
    make every timed process compile the library from source; the untimed warm-up writes it).
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _timed(command, cwd) -> float:
    start = time.perf_counter()
    subprocess.run(command, cwd=cwd, env=_env(), check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def _summary(values) -> dict:
    v = np.asarray(values, dtype=float)
    return dict(median=float(np.median(v)), q1=float(np.percentile(v, 25)),
                q3=float(np.percentile(v, 75)), min=float(v.min()), max=float(v.max()))


def measure(figures=FIGURES, repetitions: int = 7, seed: int = 0) -> dict:
    """Times the reference and the ``diagram`` command of each figure, paired per repetition.

    Args:
        figures: Figure names to draw.
        repetitions: Timed repetitions (one untimed warm-up first fills the file cache).
        seed: Seed of the shuffled order within each repetition.

    Returns:
        Seconds per command and ratios to the same repetition's reference, summarised.
    """
    if repetitions < 1:
        raise ValueError(f"repetitions must be at least 1, got {repetitions!r}")
    rng = random.Random(seed)
    commands = {"reference": REFERENCE}
    for name in figures:
        commands[name] = [sys.executable, "-m", "drake_manip", "diagram", name, "--out", f"{name}.svg"]
    seconds = {name: [] for name in commands}
    with tempfile.TemporaryDirectory() as cwd:
        for name, command in commands.items():
            _timed(command, cwd)
        for _ in range(repetitions):
            order = list(commands)
            rng.shuffle(order)
            for name in order:
                seconds[name].append(_timed(commands[name], cwd))
    ratios = {n: [t / r for t, r in zip(seconds[n], seconds["reference"])] for n in figures}
    return dict(repetitions=repetitions,
                seconds={n: _summary(v) for n, v in seconds.items()},
                ratios={n: _summary(v) for n, v in ratios.items()},
                load=list(os.getloadavg()))


def phases(figure: str = "fig7_19") -> dict:
    """Seconds of each phase of one ``diagram`` command, measured inside one process."""
    out = subprocess.run([sys.executable, "-c", f"FIG = {figure!r}\n" + _PHASES], env=_env(),
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def render_section(results: dict) -> str:
    """The RESULTS.md section of a run."""
    lines = [BEGIN, "## Rendering the block diagrams (issue 9)", "",
             f"`python -m benchmarks.diagram_timing`, {results['finished']}, "
             f"{results['timing']['repetitions']} repetitions, load average before "
             f"{', '.join(f'{x:.2f}' for x in results['load_before'])}. Each repetition runs every "
             "command as its own process in a shuffled order; a ratio divides a `diagram` command's "
             "time by the reference `python -c \"import pydrake.multibody.plant\"` of the same "
             f"repetition. Target: ratio <= {TARGET:g}.", "",
             "| command | seconds, median (q1-q3) | ratio to the reference, median (q1-q3) | met |",
             "|---|---|---|---|"]
    s, r = results["timing"]["seconds"], results["timing"]["ratios"]
    ref = s["reference"]
    lines.append(f"| `python -c \"import pydrake.multibody.plant\"` | {ref['median']:.2f} "
                 f"({ref['q1']:.2f}-{ref['q3']:.2f}) | 1 | |")
    for name, ratio in r.items():
        met = "met" if ratio["median"] <= TARGET else "NOT met"
        lines.append(f"| `drake-manip diagram {name}` | {s[name]['median']:.2f} "
                     f"({s[name]['q1']:.2f}-{s[name]['q3']:.2f}) | {ratio['median']:.2f} "
                     f"({ratio['q1']:.2f}-{ratio['q3']:.2f}) | {met} |")
    lines += ["", f"Where the time of `drake-manip diagram {results['phases_figure']}` goes (one process):",
              "", "| phase | seconds |", "|---|---|"]
    lines += [f"| {k} | {v:.3f} |" for k, v in results["phases"].items()]
    lines += ["", "- **What is timed.** The wall time of each whole process, start-up of Python "
              "included, as a user sees it; the SVG is written to a temporary folder.",
              "- **Where it goes.** Importing drake_manip is mostly importing pydrake's modules "
              "(systems, multibody, geometry); the picture itself (topology, Graphviz layout, "
              "SVG) is a small part. drake_manip's template systems name their module through "
              "`drake_manip._template_scope` (one frame, `sys._getframe`), not pydrake's "
              "`inspect.stack()` walk.", "", END]
    return "\n".join(lines)


def _write_section(path: Path, section: str):
    text = path.read_text() if path.is_file() else ""
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END):]
    else:
        text = text.rstrip() + "\n\n" + section + "\n"
    path.write_text(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.diagram_timing",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--repetitions", type=int, default=7)
    parser.add_argument("--figures", default=",".join(FIGURES))
    parser.add_argument("--out", default=str(HERE), help="folder of RESULTS.md (default: benchmarks/)")
    parser.add_argument("--render-only", action="store_true",
                        help="rewrite the RESULTS.md section from diagram_timing.json")
    args = parser.parse_args(argv)
    out = Path(args.out)
    if args.render_only:
        results = json.loads((out / "diagram_timing.json").read_text())
        _write_section(out / "RESULTS.md", render_section(results))
        return 0
    figures = tuple(f for f in args.figures.split(",") if f)
    load_before = list(os.getloadavg())
    inside = "fig7_19" if "fig7_19" in figures else figures[0]
    results = dict(timing=measure(figures, args.repetitions), phases=phases(inside),
                   phases_figure=inside, load_before=load_before,
                   finished=time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()))
    out.mkdir(parents=True, exist_ok=True)
    (out / "diagram_timing.json").write_text(json.dumps(results, indent=2) + "\n")
    _write_section(out / "RESULTS.md", render_section(results))
    print(render_section(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
