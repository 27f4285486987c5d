# The analytic stability boundaries of section 7.4.1's loops, drawn over a study's stability map.
"""Analytic boundaries of the gain-limit loops (section 7.4.1), numpy only.

The unit-mass servo k'_p = omega^2, k'_v = 2 zeta omega (7.27, 7.28):

- sampled every T, its command held: the samples obey
  [x; v]_{k+1} = (Phi - Gamma [k'_p, k'_v]) [x; v]_k with Phi = [[1, T], [0, 1]],
  Gamma = [T^2 / 2; T]; the loop is stable while the spectral radius is below
  1, and the boundary is omega T = c_s(zeta), a constant of zeta
  (:func:`sampled_boundary`); the chapter's rule is omega = omega_s / 5 = 1 / (5 T);
- its force delayed by tau: s^2 + (k'_v s + k'_p) e^{-s tau} = 0 has roots on
  the imaginary axis s = j nu omega at nu^2 = 2 zeta^2 + sqrt(4 zeta^4 + 1),
  and the boundary is omega tau = atan(2 zeta nu) / nu (:func:`delay_boundary`);
  the rule is omega = omega_delay / 3 = 1 / (3 tau);
- on the flexible joint the motor PD is collocated and stays stable; the rule
  is omega = omega_res / 2 with omega_res = sqrt(k / I_L).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["delay_boundary", "sampled_boundary", "sampled_spectral_radius"]


def sampled_spectral_radius(omega_T, zeta) -> float:
    """Spectral radius of the held unit-mass servo's sample-to-sample map.

    Args:
        omega_T: The designed frequency times the sampling period, omega T.
        zeta: The designed damping ratio.
    """
    w = float(omega_T)
    kp, kv = w * w, 2.0 * zeta * w  # gains times T^2 and T: the map depends on omega T only
    A = np.array([[1.0 - 0.5 * kp, 1.0 - 0.5 * kv], [-kp, 1.0 - kv]])
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def sampled_boundary(zeta: float) -> float:
    """c_s(zeta): the held servo is stable for omega T < c_s (bisection to 1e-12).

    Args:
        zeta: The designed damping ratio (> 0).
    """
    lo, hi = 1e-6, 1.0
    while sampled_spectral_radius(hi, zeta) < 1.0:
        hi *= 2.0
    while hi - lo > 1e-12:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if sampled_spectral_radius(mid, zeta) < 1.0 else (lo, mid)
    return 0.5 * (lo + hi)


def delay_boundary(zeta: float) -> float:
    """omega tau at which the delayed continuous servo reaches the imaginary axis.

    Args:
        zeta: The designed damping ratio (>= 0).
    """
    nu = math.sqrt(2.0 * zeta**2 + math.sqrt(4.0 * zeta**4 + 1.0))
    return math.atan(2.0 * zeta * nu) / nu
