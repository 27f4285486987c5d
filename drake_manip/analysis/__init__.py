# Analysis of closed loops: logged responses, and linear models with python-control.
"""Analysis of closed loops.

Logged responses (frequencies, damping, overshoot, step metrics), and the
linear models of a loop on python-control: the closed loop and the loop
transfer at a connection, their margins, the closed-loop poles against the
design, and the exact gain limit of a loop family.
"""

from .design_check import Design, DesignCheck, Mode, design_check, design_of, mode_of
from .linearization import closed_loop, find_plant, loop_transfer, operating_context
from .margins import Margins, margins
from .measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema, extrema, interpolate_cubic, overshoot)
from .stability_limit import rule_against_exact, spectral_abscissa, stability_limit
from .step_metrics import step_metrics

__all__ = ['Design', 'DesignCheck', 'Margins', 'Mode', 'closed_loop', 'crossing_times', 'damped_frequency',
           'damping_ratio_from_extrema', 'design_check', 'design_of', 'extrema', 'find_plant',
           'interpolate_cubic', 'loop_transfer', 'margins', 'mode_of',
           'operating_context', 'overshoot', 'rule_against_exact', 'spectral_abscissa', 'stability_limit', 'step_metrics']
