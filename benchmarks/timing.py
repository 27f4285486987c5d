# Interleaved repetitions, medians, spreads and paired ratios: timing on a shared, noisy machine.
"""Timing within one run, as ratios.

The machine is shared, so absolute times drift with the load. Every comparison
therefore runs its variants interleaved: each repetition runs every variant once,
in an order that changes from one repetition to the next, and a ratio is computed
per repetition from variants that ran seconds apart, then summarized by its median
and interquartile range over the repetitions.
"""

from __future__ import annotations

import gc
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

__all__ = ["Samples", "interleaved", "paired", "summarize"]

Run = Callable[[], tuple[float, float]]
"""One timed run: returns (wall seconds, CPU seconds)."""


@dataclass
class Samples:
    """Wall and CPU times of one variant over the repetitions."""

    name: str
    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)

    def summary(self) -> dict:
        return {"wall": summarize(self.wall), "cpu": summarize(self.cpu), "n": len(self.wall)}


def summarize(values) -> dict:
    """Median, quartiles, extremes and relative spread (IQR / median) of ``values``."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        raise ValueError("values must not be empty")
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return {"median": float(med), "q1": float(q1), "q3": float(q3), "min": float(v.min()),
            "max": float(v.max()), "spread": float((q3 - q1) / med) if med else float("nan")}


def interleaved(runs: dict[str, Run], *, repetitions: int, warmup: int = 1,
                seed: int = 0) -> dict[str, Samples]:
    """Runs every variant ``repetitions`` times, interleaved, in a shuffled order per repetition.

    Args:
        runs: Variant name -> a callable doing one timed run.
        repetitions: Timed repetitions per variant (>= 1).
        warmup: Untimed runs of each variant first (imports, caches, allocator).
        seed: Seed of the order shuffling.

    Returns:
        Variant name -> its :class:`Samples`, repetition ``i`` of every variant at index ``i``.
    """
    if repetitions < 1:
        raise ValueError(f"repetitions must be >= 1, got {repetitions!r}")
    names = list(runs)
    rng = np.random.default_rng(seed)
    for _ in range(warmup):
        for name in names:
            runs[name]()
    samples = {name: Samples(name) for name in names}
    for _ in range(repetitions):
        for k in rng.permutation(len(names)):
            name = names[int(k)]
            gc.collect()
            wall, cpu = runs[name]()
            samples[name].wall.append(wall)
            samples[name].cpu.append(cpu)
    return samples


def paired(a: Samples, b: Samples, *, how: str = "ratio") -> dict:
    """Per-repetition comparison of ``a`` with ``b``, summarized over the repetitions.

    Args:
        a, b: Samples of two variants from the same :func:`interleaved` run.
        how: ``"ratio"`` for a / b, ``"overhead"`` for (a - b) / b, ``"difference"`` for a - b.

    Returns:
        ``{"wall": summary, "cpu": summary}`` of the per-repetition values.
    """
    if len(a.wall) != len(b.wall):
        raise ValueError(f"{a.name} and {b.name} have different numbers of repetitions")
    if how not in ("ratio", "overhead", "difference"):
        raise ValueError(f"how must be 'ratio', 'overhead' or 'difference', got {how!r}")
    out = {}
    for kind in ("wall", "cpu"):
        x, y = np.asarray(getattr(a, kind)), np.asarray(getattr(b, kind))
        values = {"ratio": lambda: x / y, "overhead": lambda: (x - y) / y,
                  "difference": lambda: x - y}[how]()
        out[kind] = summarize(values)
    return out
