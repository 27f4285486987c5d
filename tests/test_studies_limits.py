"""Stability maps of the 7.4.1 loops against boundaries computed here, not from the simulation.

- The sampled servo: the held (ZOH) unit-mass PD loop's discrete-time closed-loop map,
  Phi - Gamma K with [Phi Gamma] from scipy.linalg.expm of the continuous double integrator;
  its spectral radius crosses 1 at the exact boundary.
- The delayed servo: s^2 + (k'_v s + k'_p) e^{-s tau} = 0 with a root s = j w on the
  imaginary axis: w^4 = k'_p^2 + k'_v^2 w^2 and the phase condition arg(k'_p + j k'_v w) = w tau.

The measured boundary (from the runs' ``stable`` metric) must lie within one grid step of it.
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from drake_manip.studies import Study

ZETAS = (0.5, 1.0, 2.0)
STEPS = 9  # grid points per sweep in omega
SPAN = 2.0  # the omega grid spans boundary / SPAN .. boundary * SPAN


def zoh_radius(omega, zeta, T):
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    M = np.zeros((3, 3))
    M[:2, :2], M[:2, 2:] = A, B
    E = expm(M * T)
    Phi, Gamma = E[:2, :2], E[:2, 2:]
    K = np.array([[omega**2, 2 * zeta * omega]])
    return np.max(np.abs(np.linalg.eigvals(Phi - Gamma @ K)))


def zoh_boundary(zeta, T):
    """The omega at which the held loop's spectral radius reaches 1."""
    return brentq(lambda w: zoh_radius(w, zeta, T) - 1.0, 1e-3 / T, 10.0 / T, xtol=1e-12)


def delay_boundary(zeta, tau):
    """The smallest omega at which s^2 + (kv s + kp) e^{-s tau} has a root on the imaginary axis."""
    def phase(omega):
        kp, kv = omega**2, 2 * zeta * omega
        w2 = max(np.roots([1.0, -kv**2, -kp**2]).real)  # w^4 - kv^2 w^2 - kp^2 = 0
        w = math.sqrt(w2)
        return math.atan2(kv * w, kp) - w * tau

    return brentq(phase, 1e-3 / tau, 5.0 / tau, xtol=1e-12)


def check_within_one_step(table, exact_of, fixed_name):
    for value, rows in table.groupby(fixed_name):
        rows = rows.sort_values("omega")
        omegas = rows["omega"].to_numpy()
        stable = rows["stable"].to_numpy(dtype=bool)
        step = omegas[1] / omegas[0]
        exact = exact_of(value)
        below = omegas < exact / step
        above = omegas > exact * step
        assert below.any() and above.any()
        assert stable[below].all(), (value, exact, omegas[below & ~stable])
        assert not stable[above].any(), (value, exact, omegas[above & stable])
        # The measured boundary: between the last stable and the first unstable grid point.
        first_unstable = omegas[np.argmax(~stable)]
        assert exact / step <= first_unstable <= exact * step * step


@pytest.mark.parametrize("zeta", ZETAS)
def test_sampled_servo_boundary_is_the_held_loop_eigenvalue_boundary(zeta):
    periods = (0.01, 0.02)
    centre = zoh_boundary(zeta, 0.01) * 0.01  # omega T at the boundary (the same for every T)
    lo, hi = centre / SPAN, centre * SPAN
    # omega T on a geometric grid for each period: one study per period keeps the grid step.
    tables = []
    for T in periods:
        study = Study("limit_sampling", {"omega": f"{lo / T!r}..{hi / T!r}:{STEPS}",
                                         "period": T, "zeta": zeta}, duration=60 * T)
        tables.append(study.run())
    import pandas as pd

    check_within_one_step(pd.concat(tables), lambda T: zoh_boundary(zeta, T), "period")


@pytest.mark.parametrize("zeta", ZETAS)
def test_delayed_servo_boundary_is_the_continuous_delay_boundary(zeta):
    import pandas as pd

    tables = []
    for tau in (0.03, 0.06):
        exact = delay_boundary(zeta, tau)
        study = Study("limit_delay", {"omega": f"{exact / SPAN!r}..{exact * SPAN!r}:{STEPS}",
                                      "delay": tau, "zeta": zeta}, duration=40 * tau)
        tables.append(study.run())
    check_within_one_step(pd.concat(tables), lambda tau: delay_boundary(zeta, tau), "delay")


def test_library_boundaries_agree_with_the_independent_ones():
    from drake_manip.studies import delay_boundary as lib_delay, sampled_boundary

    for zeta in ZETAS:
        assert sampled_boundary(zeta) == pytest.approx(zoh_boundary(zeta, 0.02) * 0.02, rel=1e-9)
        assert lib_delay(zeta) == pytest.approx(delay_boundary(zeta, 0.05) * 0.05, rel=1e-9)
