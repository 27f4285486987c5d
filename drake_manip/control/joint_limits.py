# Joint limits in an operational-space law: a null-space avoidance potential, a hard guard outside the null space, the mid-range posture.
"""Joint limits in the operational-space law (7.83).

For joint j with limits [l_j, u_j] and distances d_l = q_j - l_j,
d_u = u_j - q_j, two unit-mass joint accelerations act inside zones next to
each limit (zero elsewhere, so a task far from its limits is untouched):

- **avoidance**, inside the null space: the gradient of the potential
  U = 1/2 omega_a^2 sum_j (max(0, z_a - d_l)^2 + max(0, z_a - d_u)^2) with
  damping weighted by how deep the joint is in the zone,

  .. math::  a_{a,j} = \\omega_a^2 (\\max(0, z_a - d_l) - \\max(0, z_a - d_u))
             - 2 \\omega_a \\rho_j \\dot q_j, \\quad \\rho_j = \\max(0, 1 - \\min(d_l, d_u) / z_a)

  It joins the posture acceleration a_0, so its torque passes through the
  dynamically consistent null space N^T and leaves the task unchanged;
- **guard**, outside the null space: a barrier in a narrower zone z_g,

  .. math::  a_{g,j} = \\pm\\omega_g^2 z_g (z_g / \\max(d, 0.01 z_g) - 1)
             - 2 \\omega_g \\rho_j \\dot q_j \\quad (d = d_l \\text{ or } d_u < z_g)

  (pushing away from the limit, without bound as d closes), added as M^ a_g
  to the torque, so that it holds every joint inside its limits against the
  task on a plant that does not enforce them (a continuous MultibodyPlant).

Zones are capped at a quarter (avoidance) and an eighth (guard) of each
joint's range.  The default posture of the null-space task is the middle of
each joint's range where both limits are finite (:func:`mid_range_posture`).
"""

from __future__ import annotations

from dataclasses import dataclass
from operator import le as _le

import numpy as np

from .._checks import check_positive

__all__ = ["JointLimitHandling", "JointLimitTerms", "mid_range_posture", "position_limits"]


def position_limits(plant):
    """(lower, upper) position limits of ``plant``, one per position (+-inf where none).

    Args:
        plant: A finalized MultibodyPlant.
    """
    return (np.asarray(plant.GetPositionLowerLimits(), dtype=float),
            np.asarray(plant.GetPositionUpperLimits(), dtype=float))


def mid_range_posture(plant) -> np.ndarray:
    """The middle of each joint's range where both limits are finite, else the default position.

    Args:
        plant: A finalized MultibodyPlant.

    Example::

        mid_range_posture(make_plant("iiwa14")[0])   # zeros: the iiwa's limits are symmetric
    """
    q = np.asarray(plant.GetPositions(plant.CreateDefaultContext()), dtype=float).copy()
    lower, upper = position_limits(plant)
    finite = np.isfinite(lower) & np.isfinite(upper)
    q[finite] = 0.5 * (lower[finite] + upper[finite])
    return q


@dataclass(frozen=True)
class JointLimitHandling:
    """The settings of the joint-limit avoidance and guard (module docstring).

    Args:
        avoidance_zone: z_a, the width of the avoidance zone next to a limit [rad or m].
        avoidance_omega: omega_a of the null-space avoidance [rad/s].
        guard_zone: z_g < z_a, the width of the guard zone [rad or m].
        guard_omega: omega_g of the guard [rad/s].

    Example::

        OperationalSpaceController(model, task, omega=20.0,
                                   joint_limits=JointLimitHandling(avoidance_zone=0.2))
    """

    avoidance_zone: float = 0.3
    avoidance_omega: float = 10.0
    guard_zone: float = 0.1
    guard_omega: float = 40.0

    def __post_init__(self):
        owner = "JointLimitHandling"
        for name in ("avoidance_zone", "avoidance_omega", "guard_zone", "guard_omega"):
            check_positive(name, getattr(self, name), owner=owner)
        if not self.guard_zone < self.avoidance_zone:
            raise ValueError(f"{owner}: guard_zone must be smaller than avoidance_zone, got "
                             f"{self.guard_zone!r} and {self.avoidance_zone!r}")

    @classmethod
    def resolve(cls, value):
        """``"model"`` -> the defaults, None -> None (no handling), an instance -> itself.

        Args:
            value: ``"model"``, None or a :class:`JointLimitHandling`.
        """
        if value is None or isinstance(value, cls):
            return value
        if isinstance(value, str) and value == "model":
            return cls()
        raise ValueError(f"joint_limits must be 'model', None or a JointLimitHandling, got {value!r}")


class _Zone:
    """One zone law: a = omega^2 (max(0, z - d_l) - max(0, z - d_u)) - 2 omega rho q', or the barrier."""

    def __init__(self, lower, upper, width, omega, barrier=False):
        self.barrier = barrier
        # Per joint as Python floats: a step tests 7 numbers, not 7-vectors (numpy's per-call cost).
        n = np.broadcast(lower, upper, width).shape[0] if np.ndim(lower) else 1
        as_list = lambda a: np.broadcast_to(np.asarray(a, dtype=float), (n,)).tolist()  # noqa: E731
        # q_j is in the zone only where q_j < low_j = lower_j + width_j or q_j > high_j = upper_j - width_j.
        self.low, self.high = as_list(lower + width), as_list(upper - width)
        self._rows = list(zip(as_list(width), as_list(np.square(omega)), as_list(2.0 * np.asarray(omega))))
        self._n = n

    def hits(self, q, joints=None):
        """Indices of the joints inside their zone (of ``joints``, default all).

        Args:
            q: Joint positions (a list of floats; entries past the joints are ignored).
            joints: Indices of the joints to test (default: all).
        """
        low, high = self.low, self.high
        return [i for i in (range(self._n) if joints is None else joints) if not low[i] <= q[i] <= high[i]]

    def acceleration(self, q, v, hits):
        """The zone acceleration of the joints ``hits`` (zero on the others).

        Args:
            q: Joint positions (a list of floats; entries past the joints are ignored).
            v: Joint velocities (a list of floats).
            hits: The joints inside their zone (:meth:`hits`).
        """
        low, high = self.low, self.high
        a = [0.0] * self._n
        for i in hits:
            z, k, two_omega = self._rows[i]
            below, above = max(low[i] - q[i], 0.0), max(q[i] - high[i], 0.0)
            depth = min(max(below, above) / z, 1.0)
            if self.barrier:  # omega^2 z (z / max(d, 0.01 z) - 1) away from the limit
                push = k * (_push(below, z) - _push(above, z))
            else:
                push = k * (below - above)
            a[i] = push - two_omega * depth * v[i]
        return np.array(a)


def _push(inside, z):
    """z (z / max(z - inside, 0.01 z) - 1) inside the barrier zone, 0 outside it."""
    return z * (z / max(z - inside, 0.01 * z) - 1.0) if inside > 0.0 else 0.0


class JointLimitTerms:
    """The avoidance and guard accelerations of one control model's limited joints.

    Args:
        plant: The control model (its position limits; num_positions() == num_velocities()).
        handling: The :class:`JointLimitHandling`.
    """

    def __init__(self, plant, handling):
        lower, upper = position_limits(plant)
        span = upper - lower
        self.nq = plant.num_positions()
        cap = np.where(np.isfinite(span), span, np.inf)
        self.avoidance = _Zone(lower, upper, np.minimum(handling.avoidance_zone, cap / 4.0),
                               handling.avoidance_omega)
        # The guard zone lies inside the avoidance zone (z_g < z_a, and its cap is half as wide).
        self.guard = _Zone(lower, upper, np.minimum(handling.guard_zone, cap / 8.0),
                           handling.guard_omega, barrier=True)

    def accelerations(self, x):
        """(a_a, a_g) at [q; v], each None outside its zones; None while every joint is outside every zone.

        a_a joins a_0 in the null space, a_g is added outside it (module docstring).

        Args:
            x: [q; v] as a list of floats.
        """
        zone = self.avoidance
        if all(map(_le, zone.low, x)) and all(map(_le, x, zone.high)):  # the usual step: no test per joint
            return None
        hits = zone.hits(x)
        if not hits:
            return None
        v = x[self.nq:]
        guarded = self.guard.hits(x, hits)
        return zone.acceleration(x, v, hits), self.guard.acceleration(x, v, guarded) if guarded else None
