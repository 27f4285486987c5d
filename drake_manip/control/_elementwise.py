# Element-wise functions the control laws share: saturation that keeps AutoDiffXd, the smooth singularity window.
"""Element-wise functions shared by the control laws (float and AutoDiffXd values)."""

from __future__ import annotations

import numpy as np

__all__ = ["clamp", "singularity_window"]


def _value(x):
    return x.value() if hasattr(x, "value") else x


def clamp(x, limit) -> np.ndarray:
    """Each entry of ``x`` clamped to [-limit_i, limit_i] (an infinite limit leaves it).

    A clamped AutoDiffXd entry keeps its type with zero derivatives.

    Args:
        x: Vector of floats or AutoDiffXd.
        limit: Nonnegative bounds, one per entry (inf for none).
    """
    out = np.array(x, copy=True)
    if out.dtype != object:
        return np.minimum(np.maximum(out, np.negative(limit)), limit)
    for i in range(len(out)):
        if limit[i] == np.inf:
            continue
        if _value(out[i]) > limit[i]:
            out[i] = out[i] * 0.0 + limit[i]
        elif _value(out[i]) < -limit[i]:
            out[i] = out[i] * 0.0 - limit[i]
    return out


def singularity_window(ratio_squared: float, threshold_squared: float) -> float:
    """w = (1 - (r / r_0)^2)^2 for r < r_0, else 0, from r^2 and r_0^2.

    The smooth weight of a singularity damping: zero away from singularities
    (r = sigma_min / sigma_max >= r_0), one at a singular configuration
    (r = 0), continuous with a continuous slope in between.

    Args:
        ratio_squared: r^2, the squared inverse condition number.
        threshold_squared: r_0^2 > 0.
    """
    if ratio_squared >= threshold_squared:
        return 0.0
    return (1.0 - ratio_squared / threshold_squared) ** 2
