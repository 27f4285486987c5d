# The benchmark run: every section in one process, then RESULTS.md, results.json and scaling.png.
"""Runs the benchmarks and writes the report.

Usage::

    python -m benchmarks.run                  # the full run (make bench), a few minutes
    python -m benchmarks.run --config quick   # a few steps of everything (what the tests run)
    python -m benchmarks.run --sections controllers,bdsim --out /tmp/bench
    python -m benchmarks.run --render-only    # RESULTS.md again from results.json and NOTES.md

Writes ``RESULTS.md``, ``results.json``, ``scaling.png`` and ``profiles/`` into the
output directory (default: this ``benchmarks/`` directory).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import sys
import time
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from . import accuracy, report, sections
from .profiling import profile_section

__all__ = ["CONFIGS", "Config", "SECTIONS", "machine_info", "main", "run", "source_state", "versions",
           "write_report"]

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Config:
    """Durations and repetition counts of a run.

    Args:
        name: The configuration's name (in the report).
        duration: Simulated time of the controller comparisons, s.
        repetitions: Timed repetitions per variant.
        warmup: Untimed runs per variant first.
        lever_duration: Simulated time of the lever comparisons, s.
        scaling_duration: Simulated time of the scaling runs, s.
        bdsim_duration: Simulated time of the bdsim comparison, s.
        bdsim_repetitions: Timed repetitions there.
        accuracy_limit: Largest allowed error against the reference, rad.
        ladder: Tolerances tried for equal accuracy, loosest first.
        fixed_steps: Fixed steps per sample interval tried for equal accuracy, fewest first.
        profile_duration: Simulated time of each profile, s.
        profile_top: Functions listed per profile.
        write_profiles: Write the profile texts to ``profiles/``.
    """

    name: str = "full"
    duration: float = 10.0
    repetitions: int = 7
    warmup: int = 1
    lever_duration: float = 5.0
    scaling_duration: float = 3.0
    bdsim_duration: float = 5.0
    bdsim_repetitions: int = 5
    accuracy_limit: float = 1e-6
    ladder: tuple = accuracy.LADDER
    fixed_steps: tuple = accuracy.FIXED_STEPS
    profile_duration: float = 3.0
    profile_top: int = 10
    write_profiles: bool = True


CONFIGS = {
    "full": Config(),
    "quick": Config(name="quick", duration=0.02, repetitions=2, warmup=0, lever_duration=0.02,
                    scaling_duration=0.02, bdsim_duration=0.2, bdsim_repetitions=2,
                    accuracy_limit=1e-3, ladder=(1e-2, 1e-4, 1e-6), fixed_steps=(1, 4),
                    profile_duration=0.02, profile_top=5, write_profiles=False),
}

SECTIONS = ("controllers", "operational_space", "bdsim", "scaling", "levers", "profile")


def versions() -> dict[str, str]:
    """Python and the versions of the packages the numbers depend on."""
    out = {"Python": platform.python_version()}
    for name in ("drake", "numpy", "bdsim", "roboticstoolbox-python", "spatialmath-python", "scipy",
                 "pyinstrument"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out


def source_state() -> dict:
    """The checkout measured: its commit, and the library files that differ from it."""
    import subprocess

    root = HERE.parent
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, text=True,
                                capture_output=True, check=True).stdout.strip()
        changed = subprocess.run(["git", "status", "--porcelain", "--", "drake_manip", "models"],
                                 cwd=root, text=True, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {"commit": "unknown", "modified": []}
    return {"commit": commit, "modified": [line[3:] for line in changed.splitlines()]}


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine_info() -> dict:
    """CPU model, cores, and the load average now."""
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    return {"cpu_model": _cpu_model(), "cores": os.cpu_count(), "affinity": affinity,
            "load_before": list(os.getloadavg()), "platform": platform.platform()}


def run(config: Config = CONFIGS["full"], *, only=SECTIONS, out_dir: Path = HERE,
        write: bool = True, log=print) -> dict:
    """Runs the chosen sections and (with ``write``) writes the report files into ``out_dir``.

    Returns:
        The results: ``machine``, ``versions``, ``config``, ``sections`` (one dict per
        section run), ``targets`` (:func:`benchmarks.report.evaluate_targets`), ``files``.
    """
    unknown = [s for s in only if s not in SECTIONS]
    if unknown:
        raise ValueError(f"unknown sections {unknown}; the sections are {list(SECTIONS)}")
    out_dir = Path(out_dir)
    machine = machine_info()
    start = time.perf_counter()
    results = {"machine": machine, "versions": versions(), "source": source_state(),
               "config": {k: (list(v) if isinstance(v, tuple) else v)
                          for k, v in dataclasses.asdict(config).items()},
               "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "sections": {}}
    runners = {
        "controllers": lambda: sections.controllers_section(config),
        "operational_space": lambda: sections.operational_space_section(config),
        "bdsim": lambda: sections.bdsim_section(config),
        "scaling": lambda: sections.scaling_section(config),
        "levers": lambda: sections.levers_section(config),
        "profile": lambda: profile_section(config, out_dir),
    }
    for name in SECTIONS:
        if name in only:
            t0 = time.perf_counter()
            log(f"[bench] {name} ...")
            results["sections"][name] = runners[name]()
            machine.setdefault("load_during", []).append(os.getloadavg()[0])
            log(f"[bench] {name} done in {time.perf_counter() - t0:.1f} s")
    machine["load_after"] = list(os.getloadavg())
    machine["run_seconds"] = time.perf_counter() - start
    machine["other_load"] = report.other_load(machine)
    results["finished"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    results["targets"] = report.evaluate_targets(results)
    results["files"] = {}
    if write:
        write_report(results, out_dir)
    return results


def write_report(results: dict, out_dir: Path = HERE) -> dict:
    """Writes RESULTS.md (with ``NOTES.md`` beside this file, if any), results.json and scaling.png."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    plot = None
    if "scaling" in results["sections"]:
        plot = report.plot_scaling(results["sections"]["scaling"], out_dir / "scaling.png")
    notes_path = HERE / "NOTES.md"
    notes = notes_path.read_text() if notes_path.is_file() else ""
    results["files"] = {"report": str(out_dir / "RESULTS.md"), "json": str(out_dir / "results.json"),
                        "plot": None if plot is None else str(plot)}
    text = report.render(results, plot_name=None if plot is None else plot.name, notes=notes)
    (out_dir / "RESULTS.md").write_text(text)
    (out_dir / "results.json").write_text(json.dumps(results, indent=1, default=float))
    return results["files"]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.split("\n")[0])
    parser.add_argument("--config", choices=sorted(CONFIGS), default="full")
    parser.add_argument("--sections", default=",".join(SECTIONS),
                        help=f"comma-separated, from {','.join(SECTIONS)}")
    parser.add_argument("--out", type=Path, default=HERE, help="output directory")
    parser.add_argument("--render-only", action="store_true",
                        help="rewrite RESULTS.md from the output directory's results.json")
    args = parser.parse_args(argv)
    if args.render_only:
        source = args.out / "results.json"
        if not source.is_file():
            parser.error(f"--render-only needs {source}")
        files = write_report(json.loads(source.read_text()), args.out)
        print(f"wrote {files['report']}")
        return 0
    only = tuple(s for s in args.sections.split(",") if s)
    try:
        results = run(CONFIGS[args.config], only=only, out_dir=args.out)
    except ValueError as err:
        parser.error(str(err))
    for t in results["targets"]:
        met = "not measured" if t["met"] is None else ("met" if t["met"] else "NOT met")
        value = "-" if t["value"] is None else f"{t['value']:.3g}"
        print(f"{t['target']}: {value} ({t['bound']}) {met}")
    print(f"wrote {results['files'].get('report')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
