# Task-consistent handling of singular task directions: the task force blended out, the joint motion along them damped, a joint-speed guard.
"""Singular task directions of an operational-space law (7.79, 7.83).

With A = D J M^-1 J^T D = U diag(lambda_i) U^T (D of
:func:`~drake_manip.control.task_dynamics.task_scaling`), each eigen-direction
u_i of A has the ratio r_i = sqrt(lambda_i / lambda_max), the inverse
condition number of the scaled, mass-weighted Jacobian along it.  Near a
singularity (a stretched arm at the boundary of its workspace, aligned wrist
axes) the smallest r_i closes, Lambda = D A^-1 D grows without bound along
u_i, and the task force there drives the joints ever faster.  The handling,
in the spirit of Khatib's lab's singularity handler (SAI2), treats each
direction on its own:

- the task force along u_i is the exact law's times a weight
  w_i = s((r_i - r_low) / (r_high - r_low)), s the quintic smooth step
  6 x^5 - 15 x^4 + 10 x^3 clamped to [0, 1]: 1 for r_i >= r_high (the exact
  law), 0 for r_i <= r_low; a direction whose commanded motion leads out
  of the singularity (r_i grows along the joint step M^-1 J^T D u_i sign(c_i)
  of 1 mrad, c_i the exact law's command along u_i) keeps w_i = 1, so the
  task can always pull the arm back, and a reachable motion that decelerates
  into the boundary is followed exactly;
- on a direction with r_i below r_s = speed_zone * r_high, w_i is further
  multiplied by s((v_2 - v) / (v_2 - v_1)), v = max_j |q'_j| the largest joint
  speed: a task that drives the arm fast toward the boundary is faded before
  r_i reaches r_high, as soon as its joints move faster than v_1 (an arm whose
  smallest singular value closes steeply, as a Panda's elbow unfolding to
  full stretch, would otherwise reach r_high with its joints already at
  several rad/s), while a slow motion keeps the exact law down to r_high;
- the joint motion that moves the task along u_i is held by joint-space
  damping -(1 - w_i) k_s M P_i q', P_i the M-orthogonal projector onto the
  joint direction M^-1 J^T D u_i; as a task force this is
  -(1 - w_i) k_s D u_i (u_i^T D J q') / lambda_i;
- a speed guard adds -(1 - min_i w_i) k_g s((|q'_j| - v_1) / (v_2 - v_1)) q'_j
  to each joint's acceleration: zero below v_1 or while no direction is
  blended, at full strength from v_2 once one is blended out entirely.

Directions with r_i >= r_s, and with r_i >= r_high while every joint is
slower than v_1, are left as they are, so away from singularities the law is
exactly (7.83).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import check_positive

__all__ = ["SingularityHandling", "blend_weights", "smooth_step"]

_SINGLE_KIND_BLEND = (0.04, 0.1)
_MIXED_BLEND = (0.012, 0.03)
_PROBE_STEP = 1e-3  # [rad or m] largest joint step of the exit test
_RATIO_FLOOR2 = 1e-12  # lambda_i / lambda_max below which u_i's joint direction is taken as lost


def smooth_step(x):
    """The quintic smooth step s(x) = 6 x^5 - 15 x^4 + 10 x^3 on [0, 1], 0 below, 1 above.

    Args:
        x: A number or an array.

    Example::

        smooth_step(0.5)   # 0.5
    """
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def blend_weights(eigenvalues, r_low, r_high) -> np.ndarray:
    """w_i = s((r_i - r_low) / (r_high - r_low)), r_i = sqrt(lambda_i / lambda_max).

    Args:
        eigenvalues: lambda_i of D J M^-1 J^T D, ascending (floats).
        r_low: Ratio at and below which the task force along u_i is zero.
        r_high: Ratio at and above which it is the exact law's.

    Example::

        blend_weights(np.array([1e-4, 1.0]), 0.04, 0.1)   # [0, 1]
    """
    lam = np.asarray(eigenvalues, dtype=float)
    lam_max = lam[-1]
    if not lam_max > 0.0:
        return np.zeros_like(lam)
    r = np.sqrt(np.maximum(lam, 0.0) / lam_max)
    return smooth_step((r - r_low) / (r_high - r_low))


@dataclass(frozen=True)
class SingularityHandling:
    """The settings of the singular-direction handling (module docstring).

    Args:
        blend: (r_low, r_high), 0 < r_low < r_high < 1, or None: (0.04, 0.1)
            for a task of one kind (position or orientation axes only),
            (0.012, 0.03) for a task mixing both (the scaled pose task's
            ratio is about 0.3 times the position task's at the same
            distance from the workspace boundary).
        damping: k_s, the joint-space damping of the singular directions'
            joint motion [1/s].
        speed_guard: (v_1, v_2), joint speeds [rad/s or m/s] where the speed
            guard starts and where it is at full strength.
        speed_damping: k_g of the speed guard [1/s].
        speed_zone: A factor >= 1 of r_high: a direction with r_i below
            speed_zone * r_high has its task force faded as the largest joint
            speed rises from v_1 to v_2.

    Example::

        OperationalSpaceController(model, task, omega=20.0,
                                   singularity_handling=SingularityHandling(damping=30.0))
    """

    blend: tuple | None = None
    damping: float = 20.0
    speed_guard: tuple = (2.0, 2.8)
    speed_damping: float = 40.0
    speed_zone: float = 2.0

    def __post_init__(self):
        owner = "SingularityHandling"
        if self.blend is not None:
            low, high = (check_positive(f"blend[{i}]", v, owner=owner) for i, v in
                         enumerate(_pair("blend", self.blend, owner)))
            if not low < high < 1.0:
                raise ValueError(f"{owner}: blend must be (r_low, r_high) with 0 < r_low < r_high < 1, "
                                 f"got {self.blend!r}")
            object.__setattr__(self, "blend", (low, high))
        check_positive("damping", self.damping, owner=owner)
        v1, v2 = (check_positive(f"speed_guard[{i}]", v, owner=owner) for i, v in
                  enumerate(_pair("speed_guard", self.speed_guard, owner)))
        if not v1 < v2:
            raise ValueError(f"{owner}: speed_guard must be (v_1, v_2) with 0 < v_1 < v_2, "
                             f"got {self.speed_guard!r}")
        object.__setattr__(self, "speed_guard", (v1, v2))
        check_positive("speed_damping", self.speed_damping, owner=owner)
        if not check_positive("speed_zone", self.speed_zone, owner=owner) >= 1.0:
            raise ValueError(f"{owner}: speed_zone must be at least 1 (a factor of r_high), "
                             f"got {self.speed_zone!r}")

    @classmethod
    def resolve(cls, value):
        """``"default"`` -> the defaults, None -> None (no handling), an instance -> itself.

        Args:
            value: ``"default"``, None or a :class:`SingularityHandling`.
        """
        if value is None or isinstance(value, cls):
            return value
        if isinstance(value, str) and value == "default":
            return cls()
        raise ValueError(f"singularity_handling must be 'default', None or a SingularityHandling, "
                         f"got {value!r}")

    def thresholds(self, mixed: bool) -> tuple:
        """(r_low, r_high) for a task that mixes rotational and translational axes or not.

        Args:
            mixed: True for a task with both kinds of axes.
        """
        if self.blend is not None:
            return self.blend
        return _MIXED_BLEND if mixed else _SINGLE_KIND_BLEND


def _pair(name, value, owner):
    try:
        pair = tuple(value)
    except TypeError:
        pair = ()
    if len(pair) != 2:
        raise ValueError(f"{owner}: {name} must be a pair of numbers, got {value!r}")
    return pair


class SingularDirections:
    """The handling's per-step arithmetic for one law (floats; AutoDiffXd right-hand sides).

    Args:
        handling: The :class:`SingularityHandling`.
        mixed: Whether the task mixes rotational and translational axes.
    """

    def __init__(self, handling, mixed):
        self.r_low, self.r_high = handling.thresholds(mixed)
        self.r_speed = handling.speed_zone * self.r_high
        self.t2 = self.r_high * self.r_high
        self.speed_t2 = self.r_speed * self.r_speed
        self.damping = handling.damping
        self.v1, self.v2 = handling.speed_guard
        self.speed_damping = handling.speed_damping
        self.engaged = 0.0  # 1 - min_i w_i at the last evaluation: how far the handling is engaged

    def weights(self, lam, c, d, U, Minv_JT, ratios_at, speed=None):
        """w_i: the ratio blend, 1 where the commanded motion leads out of the singularity, times the speed blend.

        Args:
            lam: Eigenvalues of A (ascending).
            c: U^T D r, the exact law's command along each u_i (floats).
            d: The scaling D's diagonal.
            U: The eigenvectors of A.
            Minv_JT: M^-1 J^T (floats).
            ratios_at: r_i at q + a joint step, a function of the step.
            speed: max_j |q'_j|, the largest joint speed, or None: no speed blend.
        """
        w = blend_weights(lam, self.r_low, self.r_high)
        r_now = np.sqrt(np.maximum(lam, 0.0) / lam[-1]) if lam[-1] > 0.0 else np.zeros_like(lam)
        for i in np.flatnonzero(w < 1.0):
            direction = Minv_JT @ (d * U[:, i]) * np.sign(c[i])
            size = np.max(np.abs(direction))
            if not size > 0.0:
                continue
            if ratios_at(direction * (_PROBE_STEP / size))[i] > r_now[i]:
                w[i] = 1.0  # the commanded motion along u_i opens the singular value: exact law
        if speed is not None and speed > self.v1:
            w[r_now < self.r_speed] *= smooth_step((self.v2 - speed) / (self.v2 - self.v1))
        return w

    def bound2(self, v):
        """The squared ratio below which a direction is handled: r_s^2 while a joint is faster than v_1, else r_high^2.

        Args:
            v: q' (a list of floats or an array).
        """
        v = v.tolist() if isinstance(v, np.ndarray) else v
        return self.speed_t2 if max(map(abs, v), default=0.0) > self.v1 else self.t2

    def force(self, lam, U, d, r, xdot, delta2=0.0, w=None):
        """The handled task force: D U (w / (lambda + delta^2) U^T D r - (1 - w) k_s / lambda U^T D x').

        Args:
            lam: Eigenvalues of A = D J M^-1 J^T D (floats, ascending).
            U: Its eigenvectors (columns).
            d: The scaling D's diagonal.
            r: The right-hand side Omega F' - J' q' - J a_0 of the exact law.
            xdot: J q', the task velocity.
            delta2: The Lambda regularization's delta^2 of the exact law.
            w: The weights (default :func:`blend_weights`).
        """
        if w is None:
            w = blend_weights(lam, self.r_low, self.r_high)
        self.engaged = 1.0 - float(w.min())
        floor = _RATIO_FLOOR2 * max(float(lam[-1]), 0.0)
        held = (1.0 - w) * self.damping / np.maximum(lam, floor if floor > 0.0 else 1.0)
        exact = w / (lam + delta2)
        return d * (U @ (exact * (U.T @ (d * r)) - held * (U.T @ (d * xdot))))

    def speed_acceleration(self, v):
        """-k_g s((|q'_j| - v_1) / (v_2 - v_1)) q'_j, or None while every joint is slower than v_1.

        Args:
            v: q' (floats or AutoDiffXd).
        """
        speed = np.abs(_float_values(v))
        if not speed.max(initial=0.0) > self.v1:
            return None
        return -self.speed_damping * smooth_step((speed - self.v1) / (self.v2 - self.v1)) * v


def _float_values(a):
    a = np.asarray(a)
    if a.dtype != object:
        return a
    return np.array([x.value() for x in a], dtype=float)
