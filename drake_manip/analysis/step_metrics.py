# Rise time, overshoot and settling time of a logged step response, on python-control's step_info.
"""Step metrics of a logged response.

:func:`step_metrics` reads one column of a logged signal as a step from its
first value to the goal (default: its final value) and hands it to
``control.step_info``: rise time (10 % to 90 % of the step), overshoot
[% of the step], settling time (within 2 % of the step for good), peak and
peak time.  For a linear loop they equal ``step_info`` of the linear model's
step response on the same time grid.
"""

from __future__ import annotations

import control
import numpy as np

from .._checks import check_array, check_number
from ..loops import Signal, SimulationResult

__all__ = ["step_metrics"]


def step_metrics(result, signal: str = "state", column: str | int = 0, *, goal=None,
                 settling_threshold: float = 0.02, rise_limits=(0.1, 0.9)) -> dict:
    """Rise time, overshoot and settling time of a logged step response.

    Args:
        result: A :class:`~drake_manip.loops.SimulationResult` or a :class:`~drake_manip.loops.Signal`.
        signal: The logged signal's name (for a result).
        column: Its column, by label or index.
        goal: The value the step goes to (default: the last logged value).
        settling_threshold: The band of the settling time, a fraction of the step.
        rise_limits: The fractions of the step between which the rise time is measured.

    Returns:
        ``control.step_info``'s dict: ``RiseTime``, ``SettlingTime``,
        ``SettlingMin``, ``SettlingMax``, ``Overshoot``, ``Undershoot``, ``Peak``,
        ``PeakTime``, ``SteadyStateValue``, in the step's units measured from its
        start, times from the log's first sample.

    Raises:
        ValueError: An empty log, a ``signal`` that was not logged, a step of zero size, a
            ``goal`` that is not finite, a bad threshold or limits.
        TypeError: ``result`` of another kind.

    Example:
        >>> r = loop.simulate(3.0, positions=[0.0])
        >>> step_metrics(r)["Overshoot"]  # 100 exp(-pi zeta / sqrt(1 - zeta^2)) (7.24)
    """
    if isinstance(result, SimulationResult):
        if not isinstance(signal, str) or signal not in result.signals:
            raise ValueError(f"signal must be one of the logged signals {sorted(result.signals)}, "
                             f"got {signal!r}")
        s = result[signal]
    elif isinstance(result, Signal):
        s = result
    else:
        raise TypeError(f"result must be a SimulationResult or a Signal, got {type(result).__name__}")
    if not 0 < check_number("settling_threshold", settling_threshold) < 1:
        raise ValueError(f"settling_threshold must be in (0, 1), got {settling_threshold!r}")
    limits = check_array("rise_limits", rise_limits)
    if limits.shape != (2,):
        raise ValueError(f"rise_limits must be two fractions (low, high), got {rise_limits!r}")
    lo, hi = (float(x) for x in limits)
    if not 0 <= lo < hi <= 1:
        raise ValueError(f"rise_limits must be 0 <= low < high <= 1, got {rise_limits!r}")
    y = np.asarray(s[column] if isinstance(column, str) else s.values[:, column], dtype=float)
    if y.size < 2:
        raise ValueError(f"signal {signal!r} holds {y.size} samples; a step needs at least 2")
    y0 = y[0]
    final = y[-1] if goal is None else check_number("goal", goal)
    if final == y0:
        raise ValueError("the step has zero size (goal equals the first value)")
    t = s.time - s.time[0]
    return control.step_info(y - y0, T=t, yfinal=final - y0, SettlingTimeThreshold=settling_threshold,
                             RiseTimeLimits=(lo, hi))
