# Analysis of logged responses (frequencies, damping, overshoot).
"""Analysis of logged responses (frequencies, damping, overshoot).
"""

from .measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema, extrema, interpolate_cubic, overshoot)

__all__ = ['crossing_times', 'damped_frequency', 'damping_ratio_from_extrema', 'extrema', 'interpolate_cubic', 'overshoot']
