# Gain design (numpy only, the lowest layer).
"""Gain design (numpy only, the lowest layer).

- :mod:`~drake_manip.design.gains`: servo gains from a closed-loop frequency and damping ratio
  (7.23-7.28) and through a gear reduction (7.46-7.52);
- :mod:`~drake_manip.design.second_order`: second-order responses (7.4-7.14), the PD and PID
  steady state under a disturbance (7.36-7.45);
- :mod:`~drake_manip.design.limits`: the gain limits of section 7.4.1;
- :mod:`~drake_manip.design.two_link`: the two-link arm's parameters and closed-form dynamics (7.53);
- :mod:`~drake_manip.design.magnitudes`: the physical ranges of the models' masses, lengths,
  inertias and gear ratios, which keep M(q) finite.
"""

from .gains import effective_damping, effective_inertia, geared_gains, physical_gains, unit_mass_gains
from .limits import GainLimit, GainLimitError, GainLimitWarning, check_gain_limits, max_admissible_omega
from .second_order import (SecondOrderResponse, analyze_second_order, disturbance_steady_state_error,
                           pid_characteristic_roots, pid_is_stable, pole_tolerance)
from .two_link import (DEFAULT_EFFORT_LIMIT, PLANES, STANDARD_GRAVITY, TwoLinkParams, TwoLinkTerms,
                       two_link_jacobian, two_link_position, two_link_potential_energy, two_link_terms)

__all__ = ['DEFAULT_EFFORT_LIMIT', 'GainLimit', 'GainLimitError', 'GainLimitWarning', 'PLANES',
           'STANDARD_GRAVITY', 'SecondOrderResponse', 'TwoLinkParams', 'TwoLinkTerms',
           'analyze_second_order', 'check_gain_limits', 'disturbance_steady_state_error',
           'effective_damping', 'effective_inertia', 'geared_gains', 'max_admissible_omega',
           'physical_gains', 'pid_characteristic_roots', 'pid_is_stable', 'pole_tolerance',
           'two_link_jacobian',
           'two_link_position', 'two_link_potential_energy', 'two_link_terms', 'unit_mass_gains']
