# Equal accuracy: the reference solution, the error of a run, and each simulator's loosest passing tolerance.
"""Comparing simulators at equal accuracy.

Each simulator is run at the loosest tolerance whose run stays within ``limit``
(1e-6 rad) of the reference solution at every sample time; Drake's Runge-Kutta 5
also without error control, at the fewest fixed steps per sample interval that
meet the limit. The reference is the
closed-form error dynamics of computed torque with a perfect model
(:meth:`benchmarks.tasks.TrackingTask.reference_positions`); a Drake run with
Runge-Kutta 5 at accuracy 1e-12 checks it (:func:`reference_check`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

__all__ = ["FIXED_STEPS", "LADDER", "bdsim_settings", "drake_fixed_step_settings", "drake_settings",
           "fixed_step_config", "loosest_passing", "max_error", "reference_check", "sample_times"]

LADDER = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9,
          1e-9, 3e-10, 1e-10, 1e-11)
"""Tolerances tried, loosest first."""

FIXED_STEPS = (1, 2, 3, 4, 5, 6, 8, 10, 16, 20, 32, 40)
"""Fixed steps per sample interval tried, fewest (loosest) first."""


def sample_times(duration: float, count: int = 51) -> np.ndarray:
    """``count`` uniformly spaced times from 0 to ``duration``, where runs are compared."""
    return np.linspace(0.0, float(duration), int(count))


def max_error(positions, task, times) -> float:
    """Largest |q(t) - q_ref(t)| over joints and sample times, rad."""
    return float(np.abs(np.asarray(positions) - task.reference_positions(times)).max())


def loosest_passing(error_of: Callable[[float], float], *, limit: float,
                    ladder=LADDER) -> dict:
    """The loosest tolerance of ``ladder`` whose run's error is at most ``limit``.

    Returns:
        ``{"tolerance": tol or None, "error": its error, "tried": [(tol, error), ...]}``.
    """
    tried = []
    for tol in ladder:
        err = error_of(tol)
        tried.append((tol, err))
        if err <= limit:
            return {"tolerance": tol, "error": err, "tried": tried}
    return {"tolerance": None, "error": None, "tried": tried}


def drake_settings(loop, times, *, limit: float,
                   schemes=("runge_kutta3", "runge_kutta5"), ladder=LADDER) -> dict:
    """Per integration scheme, the loosest passing accuracy of a continuous Drake loop."""
    out = {}
    for scheme in schemes:
        def error_of(tol, scheme=scheme):
            config = SimulatorConfig(integration_scheme=scheme, accuracy=tol)
            return max_error(loop.sampled_run(times, config)[2], loop.task, times)
        out[scheme] = loosest_passing(error_of, limit=limit, ladder=ladder)
    return out


def fixed_step_config(scheme: str, interval: float, steps: int) -> dict:
    """SimulatorConfig fields of ``scheme`` without error control, ``steps`` equal steps per ``interval``.

    The run stops at every sample time (``Loop.sampled_run``), so the step is
    ``interval / steps``. The maximum step is that times (1 + 1e-9): with exactly
    ``interval / steps`` the accumulated time falls short of the sample time by a rounding
    error and the integrator adds a step of ~1e-17 s (a full set of stage evaluations) per
    interval; a hair longer, the last step of each interval is shortened to land on the
    sample time instead.
    """
    return {"integration_scheme": scheme, "use_error_control": False,
            "max_step_size": float(interval) / int(steps) * (1.0 + 1e-9)}


def drake_fixed_step_settings(loop, times, *, limit: float, schemes=("runge_kutta5",),
                              steps=FIXED_STEPS) -> dict:
    """Per scheme, the fewest fixed steps per sample interval whose run meets ``limit``.

    Returns:
        ``{"<scheme> fixed step": {"tolerance": steps per interval or None, "step": h, ...}}``
        (the fields of :func:`loosest_passing`, ``step`` in s).
    """
    interval = float(times[1] - times[0])
    out = {}
    for scheme in schemes:
        def error_of(k, scheme=scheme):
            config = SimulatorConfig(**fixed_step_config(scheme, interval, k))
            return max_error(loop.sampled_run(times, config)[2], loop.task, times)
        found = loosest_passing(error_of, limit=limit, ladder=steps)
        found["step"] = None if found["tolerance"] is None else interval / found["tolerance"]
        out[f"{scheme} fixed step"] = found
    return out


def bdsim_settings(bdsim_loop, times, *, limit: float, solvers=("RK45", "DOP853"),
                   ladder=LADDER) -> dict:
    """Per solve_ivp method, the loosest passing rtol (= atol) of the bdsim loop."""
    out = {}
    for solver in solvers:
        def error_of(tol, solver=solver):
            q = bdsim_loop.sampled_run(times, solver=solver, rtol=tol, atol=tol)[2]
            return max_error(q, bdsim_loop.task, times)
        out[solver] = loosest_passing(error_of, limit=limit, ladder=ladder)
    return out


def reference_check(loop, times) -> float:
    """Largest difference between the closed-form reference and a Drake RK5 run at accuracy 1e-12."""
    config = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-12)
    return max_error(loop.sampled_run(times, config)[2], loop.task, times)
