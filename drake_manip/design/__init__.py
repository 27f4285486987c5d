# Gain design (numpy only, the lowest layer).
"""Gain design (numpy only, the lowest layer).

Servo gains from a closed-loop frequency and damping ratio (7.23-7.28), gear reduction
(7.46-7.52), second-order responses, the PID's steady state (7.36-7.45), the gain limits of
section 7.4.1, and the two-link arm's closed-form dynamics (7.53).
"""

from .gains import (CRITICAL_DAMPING_RTOL, GainLimit, GainLimitError, GainLimitWarning, SecondOrderResponse, analyze_second_order, check_gain_limits, disturbance_steady_state_error, effective_damping, effective_inertia, geared_gains, max_admissible_omega, motor_side_damping, motor_side_inertia, pd_closed_loop, physical_gains, pid_characteristic_roots, pid_is_stable, pid_steady_state_error, scale_gains, unit_mass_gains)
from .two_link import (STANDARD_GRAVITY, TwoLinkTerms, two_link_jacobian, two_link_position, two_link_potential_energy, two_link_terms)

__all__ = ['CRITICAL_DAMPING_RTOL', 'GainLimit', 'GainLimitError', 'GainLimitWarning', 'STANDARD_GRAVITY', 'SecondOrderResponse', 'TwoLinkTerms', 'analyze_second_order', 'check_gain_limits', 'disturbance_steady_state_error', 'effective_damping', 'effective_inertia', 'geared_gains', 'max_admissible_omega', 'motor_side_damping', 'motor_side_inertia', 'pd_closed_loop', 'physical_gains', 'pid_characteristic_roots', 'pid_is_stable', 'pid_steady_state_error', 'scale_gains', 'two_link_jacobian', 'two_link_position', 'two_link_potential_energy', 'two_link_terms', 'unit_mass_gains']
