# The object several arms hold (Fig 7.20): its rigid-body dynamics about the object frame and the sharing of its wrench among the grasps.
"""The grasped object of cooperative manipulation (Fig 7.20).

The object's dynamics about its frame O (Newton-Euler, world frame, [w; v])

    Lambda_L x'' + mu_L + p_L = sum_i W_i

(:func:`object_dynamics`), the grasp matrix G mapping the wrenches at the grasp
points to one at O (:func:`grasp_matrix`), and the shares W_i of a wrench at
O among the arms (:func:`distribute_wrench`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.tree import RotationalInertia, SpatialInertia

from ..design.magnitudes import MAGNITUDE_RANGES, check_magnitudes

from .._checks import (ArgumentTypeError, check_array, check_choice, check_positive, check_result,
                       overflow_checked)

__all__ = [
    "DISTRIBUTIONS",
    "GraspedObject",
    "distribute_wrench",
    "grasp_matrix",
    "object_dynamics",
]

DISTRIBUTIONS = ("min_norm", "equal")
"""Ways to share the object's wrench among the arms (:func:`distribute_wrench`)."""


def _skew(p):
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _vector(name, value, unit, shape=(3,)):
    """``value`` as a finite float array of ``shape``, or a ValueError naming ``name``."""
    arr = check_array(name, value, unit=unit)
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape} ({unit}), got {value!r}")
    return arr


def _points(name, value):
    """k >= 1 points as a k x 3 finite float array."""
    arr = np.atleast_2d(check_array(name, value, unit="m"))
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] == 0:
        raise ValueError(f"{name} must be one or more 3-vectors (m), got {value!r}")
    return arr


@dataclass(frozen=True)
class GraspedObject:
    """The rigid body the arms hold: mass, centre of mass and rotational inertia.

    The mass, inertia and centre of mass are held to the physical ranges of
    :mod:`~drake_manip.design.magnitudes` (1e-6 to 1e6 kg, inertia entries up to 1e12 kg m^2,
    |p_OC| up to 1e6 m).

    Args:
        mass: m [kg] (> 0).
        inertia: Rotational inertia about the centre of mass, in the object
            frame O, 3 x 3 [kg m^2] (symmetric, positive semi-definite).
        com: p_OC, the centre of mass in O [m] (default the origin).
    """

    mass: float
    inertia: tuple
    com: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        check_positive("mass", self.mass, unit="kg", owner="GraspedObject")
        check_magnitudes(self, {"mass": "mass"})
        try:
            I = check_array("inertia", self.inertia, unit="kg m^2", owner="GraspedObject")
        except ArgumentTypeError:
            raise
        except ValueError:
            I = None
        if I is None or I.shape != (3, 3) or not np.allclose(I, I.T):
            raise ValueError(f"inertia must be a symmetric 3 x 3 matrix, got {self.inertia!r}")
        if np.max(np.abs(I)) > MAGNITUDE_RANGES["inertia"][1]:
            raise ValueError(f"GraspedObject.inertia must have entries of at most "
                             f"{MAGNITUDE_RANGES['inertia'][1]:g} kg m^2, got {self.inertia!r}")
        if np.min(np.linalg.eigvalsh(I)) < -1e-12 * max(1.0, np.max(np.abs(I))):
            raise ValueError("inertia must be positive semi-definite")
        try:
            c = _vector("com", self.com, "m")
        except ArgumentTypeError:
            raise
        except ValueError:
            raise ValueError(f"com must be 3 finite numbers, got {self.com!r}") from None
        check_magnitudes(self, {"com": "position"})
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "inertia", tuple(tuple(float(v) for v in row) for row in I))
        object.__setattr__(self, "com", tuple(float(v) for v in c))

    @classmethod
    def box(cls, mass, size) -> "GraspedObject":
        """A uniform box of ``size`` (lx, ly, lz) [m] centred at O, axes along O's."""
        lx, ly, lz = (check_positive("size", s) for s in size)
        m = check_positive("mass", mass)
        I = m / 12.0 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
        return cls(m, I)

    def spatial_inertia(self) -> SpatialInertia:
        """Drake's SpatialInertia of the object about O, expressed in O."""
        I = np.asarray(self.inertia)
        central = RotationalInertia(I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])
        return SpatialInertia.MakeFromCentralInertia(self.mass, np.asarray(self.com), central)


@overflow_checked
def object_dynamics(obj, R_WO, w_WO, gravity=(0.0, 0.0, -9.81)):
    """Lambda_L, mu_L, p_L of the object about O, world frame, [w; v] order.

    Newton-Euler with p = R_WO p_OC and I_C = R_WO I R_WO^T:

        Lambda_L = [[I_C - m [p]^2, m [p]], [-m [p], m 1]]   (the spatial inertia about O)
        mu_L = [w x I_C w + m p x (w x (w x p)); m w x (w x p)]
        p_L = [-m p x g; -m g]

    so that the wrench on the object at O is Lambda_L [alpha; a_O] + mu_L + p_L.

    Args:
        obj: The :class:`GraspedObject`.
        R_WO: Its orientation (RotationMatrix or 3 x 3).
        w_WO: Its angular velocity, world frame [rad/s].
        gravity: The gravity vector [m/s^2].

    Returns:
        (Lambda_L 6 x 6, mu_L 6, p_L 6).

    Raises:
        ValueError: ``R_WO`` is not a rotation, a vector is not 3 finite numbers, or mu_L or
            p_L overflows (ArgumentTypeError, also a TypeError, for an ``obj`` that is not a
            GraspedObject).
    """
    if not isinstance(obj, GraspedObject):
        raise ArgumentTypeError(f"obj must be a GraspedObject, got {type(obj).__name__}")
    R = R_WO.matrix() if isinstance(R_WO, RotationMatrix) else _vector("R_WO", R_WO, "", (3, 3))
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0.0):
        raise ValueError(f"R_WO must be a rotation matrix (R^T R = I, det R = +1 to 1e-9), got {R_WO!r}")
    w = _vector("w_WO", w_WO, "rad/s")
    g = _vector("gravity", gravity, "m/s^2")
    Lambda, mu, p_L = _object_dynamics(obj, R, w, g)
    given = {"w_WO": w_WO, "gravity": gravity}
    return Lambda, check_result("mu_L", mu, given), check_result("p_L", p_L, given)


def _object_dynamics(obj, R, w, g):
    """:func:`object_dynamics` of checked arrays, as the cooperative controller evaluates it at every step."""
    m = obj.mass
    p = R @ np.asarray(obj.com)
    I_C = R @ np.asarray(obj.inertia) @ R.T
    P = _skew(p)
    Lambda = np.block([[I_C - m * P @ P, m * P], [-m * P, m * np.eye(3)]])
    centripetal = np.cross(w, np.cross(w, p))
    mu = np.concatenate([np.cross(w, I_C @ w) + m * np.cross(p, centripetal), m * centripetal])
    p_L = np.concatenate([-m * np.cross(p, g), -m * g])
    return Lambda, mu, p_L


@overflow_checked
def grasp_matrix(p_WO, grasp_points_W) -> np.ndarray:
    """G with W_O = G [W_1; ...; W_k]: wrenches [m; f] at the grasp points to one at O.

    G_i = [[1, [p_Gi - p_O]], [0, 1]]  (the moment of f_i about O added), world frame.

    Args:
        p_WO: The object frame's origin [m].
        grasp_points_W: The k grasp points [m].

    Returns:
        G, 6 x 6k.

    Raises:
        ValueError: A point is not 3 finite numbers, or G overflows.
    """
    p_WO = _vector("p_WO", p_WO, "m")
    G = _grasp_matrix(p_WO, _points("grasp_points_W", grasp_points_W))
    return check_result("G", G, {"p_WO": p_WO.tolist(), "grasp_points_W": grasp_points_W})


def _grasp_matrix(p_WO, points):
    blocks = []
    for p in points:
        G = np.eye(6)
        G[:3, 3:] = _skew(p - p_WO)
        blocks.append(G)
    return np.hstack(blocks)


@overflow_checked
def distribute_wrench(wrench_O, p_WO, grasp_points_W, method="min_norm") -> np.ndarray:
    """Shares W_i (at O, world frame, summing to ``wrench_O``) of the object's wrench.

    ``"min_norm"``: the wrenches at the grasp points of least Euclidean norm
    that produce ``wrench_O``, W_G = G^T (G G^T)^-1 W_O; they lie in the row
    space of G, so they hold no internal (squeezing) wrench, which lies in its
    null space.  Each is returned moved to O (W_i = G_i W_G,i).
    ``"equal"``: W_i = W_O / k.

    Args:
        wrench_O: [m; f] needed at O [N m, N].
        p_WO: O's origin [m].
        grasp_points_W: The k grasp points [m].
        method: One of :data:`DISTRIBUTIONS`.

    Returns:
        k x 6 array of the shares at O.

    Raises:
        ValueError: ``wrench_O`` is not 6 finite numbers, a point not 3, ``method`` not one
            of :data:`DISTRIBUTIONS`, or the shares overflow.
    """
    W = _vector("wrench_O", wrench_O, "N m, N", (6,))
    points = _points("grasp_points_W", grasp_points_W)
    p_WO = _vector("p_WO", p_WO, "m")
    check_choice("method", method, DISTRIBUTIONS)
    shares = _distribute_wrench(W, p_WO, points, method)
    return check_result("shares", shares, {"wrench_O": wrench_O, "p_WO": p_WO.tolist()})


def _distribute_wrench(W, p_WO, points, method):
    """:func:`distribute_wrench` of checked arrays, as the cooperative controller evaluates it at every step."""
    k = points.shape[0]
    if method == "equal":
        return np.tile(W / k, (k, 1))
    G = _grasp_matrix(p_WO, points)
    W_G = G.T @ np.linalg.solve(G @ G.T, W)
    return np.array([G[:, 6 * i:6 * i + 6] @ W_G[6 * i:6 * i + 6] for i in range(k)])
