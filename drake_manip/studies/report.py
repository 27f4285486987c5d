# Text about studies: the scenario listing and a study's summary lines.
"""Text for the command line: the scenarios and a study's summary.

Example::

    print(scenarios_text())
"""

from __future__ import annotations

import numpy as np

from .plots import write_plots
from .scenarios import get_scenario, scenario_names

__all__ = ["scenarios_text", "summary_lines", "write_plots"]


def scenarios_text() -> str:
    """Every scenario, its one line, and per parameter its unit, range, default and kind."""
    lines = []
    for name in scenario_names():
        sc = get_scenario(name)
        lines.append(f"{name}: {sc.doc} (default duration {sc.duration:g} s)")
        width = max(len(p.name) for p in sc.parameters)
        for p in sc.parameters:
            unit = f"[{p.unit}]" if p.unit else ""
            kind = "structural" if p.structural else "context"
            lines.append(f"  {p.name:<{width}}  {unit:<10} {p.range_text():<22} default "
                         f"{p.default!s:<8} {kind}: {p.doc}")
    return "\n".join(lines)


def summary_lines(study, table) -> list[str]:
    """A few lines on a finished study: runs, stable, diverged, failed, metric ranges."""
    n = len(table)
    stable = int(table["stable"].astype(bool).sum())
    diverged = int(table["diverged"].astype(bool).sum())
    failed = table[table["error"].astype(bool)]
    lines = [f"{study.scenario.name}: {n} runs of {study.duration:g} s; {stable} stable, "
             f"{diverged} diverged, {len(failed)} failed; "
             f"{table['wall_time'].sum():.1f} s of run time"]
    for m in ("steady_state_error", "overshoot", "settling_time", "peak_torque"):
        v = table[m].astype(float).to_numpy()
        v = v[np.isfinite(v)]
        if v.size:
            lines.append(f"  {m}: min {v.min():.4g}, median {np.median(v):.4g}, max {v.max():.4g}")
    for _, row in failed.head(3).iterrows():
        lines.append(f"  run {row['run']} failed: {row['error']}")
    return lines
