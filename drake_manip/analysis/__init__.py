# Analysis of logged responses (frequencies, damping, overshoot).
"""Analysis of logged responses (frequencies, damping, overshoot).
"""

from .measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema, extrema, integral_squared_error, interpolate_cubic, overshoot)

__all__ = ['crossing_times', 'damped_frequency', 'damping_ratio_from_extrema', 'extrema', 'integral_squared_error', 'interpolate_cubic', 'overshoot']
