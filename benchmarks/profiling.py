# Profiles of our controllers in the loop (pyinstrument): where a simulation step's time goes.
"""Profiling our controllers with pyinstrument.

pyinstrument samples the Python stack; time spent in Drake's C++ is attributed to
the Python frame that called it (``AdvanceTo`` for the plant's own dynamics, a
controller's output calc for what that calc asks of Drake). Each profile is
written as text to ``benchmarks/profiles/<name>.txt``, and its functions with the
largest self time go into the report.
"""

from __future__ import annotations

import re
from pathlib import Path

from .levers import lever_factory
from .sections import OURS_CT, OURS_OSC, PY_CT, _osc_task, arms
from .tasks import TrackingTask, build_loop
from .variants import ours_computed_torque, ours_operational_space

__all__ = ["profile_loop", "profile_section"]


def _self_times(frame, acc):
    children = list(frame.children)
    own = frame.time - sum(child.time for child in children if not child.is_synthetic)
    key = f"{frame.function} ({frame.file_path_short}:{frame.line_no})"
    acc[key] = acc.get(key, 0.0) + own
    for child in children:
        if not child.is_synthetic:
            _self_times(child, acc)
    return acc


def profile_loop(loop, duration: float, *, interval: float = 1e-4):
    """Profiles one run of ``loop``; returns (text report, {function: self seconds}, total seconds)."""
    from pyinstrument import Profiler

    profiler = Profiler(interval=interval)
    profiler.start()
    loop.run(duration)
    profiler.stop()
    session = profiler.last_session
    root = session.root_frame()
    text = profiler.output_text(unicode=False, color=False)
    return text, (_self_times(root, {}) if root is not None else {}), session.duration


def _slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def profile_section(cfg, out_dir: Path) -> dict:
    """Profiles ours (and the one-LeafSystem Python computed torque) on each arm, discrete 1 kHz."""
    try:
        import pyinstrument  # noqa: F401
    except ImportError as err:
        return {"not_measured": f"pyinstrument is not installed ({err})"}
    ct, ct_reason = ours_computed_torque()
    osc, osc_reason = ours_operational_space(duration=cfg.profile_duration + 1.0)
    profiles, not_measured = [], []
    for name, reason in ((OURS_CT, ct_reason), (OURS_OSC, osc_reason)):
        if reason is not None:
            not_measured.append(f"{name}: {reason}")
    out_dir = Path(out_dir) / "profiles"
    for dofs, arm in arms().items():
        if dofs == 14 or arm is None:
            continue
        task = TrackingTask.for_arm(arm)
        runs = [(OURS_CT, ct, task), (PY_CT, lever_factory(), task)]
        if dofs == 7:
            runs.append((OURS_OSC, osc, _osc_task(arm)))
        for name, factory, run_task in runs:
            if factory is None:
                continue
            loop = build_loop(run_task, factory, time_step=1e-3, name=name)
            text, selfs, total = profile_loop(loop, cfg.profile_duration)
            path = None
            if cfg.write_profiles:
                out_dir.mkdir(parents=True, exist_ok=True)
                path = out_dir / f"{_slug(arm.label)}__{_slug(name)}.txt"
                path.write_text(text)
            top = sorted(selfs.items(), key=lambda kv: -kv[1])[: cfg.profile_top]
            profiles.append({"arm": arm.label, "controller": name, "duration": cfg.profile_duration,
                             "total_s": total, "file": None if path is None else path.name,
                             "top_self": [{"function": k, "self_s": v, "share": v / total if total else 0.0}
                                          for k, v in top]})
    return {"profiles": profiles, "not_measured": not_measured}
