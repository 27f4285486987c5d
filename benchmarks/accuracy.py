# Equal accuracy: the reference solution, the error of a run, and each simulator's loosest passing tolerance.
"""Comparing simulators at equal accuracy.

Each simulator is run at the loosest tolerance whose run stays within ``limit``
(1e-6 rad) of the reference solution at every sample time. The reference is the
closed-form error dynamics of computed torque with a perfect model
(:meth:`benchmarks.tasks.TrackingTask.reference_positions`); a Drake run with
Runge-Kutta 5 at accuracy 1e-12 checks it (:func:`reference_check`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

__all__ = ["LADDER", "bdsim_settings", "drake_settings", "loosest_passing", "max_error",
           "reference_check", "sample_times"]

LADDER = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9,
          1e-9, 3e-10, 1e-10, 1e-11)
"""Tolerances tried, loosest first."""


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
