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

from .._checks import check_positive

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


@dataclass(frozen=True)
class GraspedObject:
    """The rigid body the arms hold: mass, centre of mass and rotational inertia.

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
        check_positive("mass", self.mass)
        I = np.asarray(self.inertia, dtype=float)
        if I.shape != (3, 3) or not np.all(np.isfinite(I)) or not np.allclose(I, I.T):
            raise ValueError(f"inertia must be a symmetric 3 x 3 matrix, got {self.inertia!r}")
        if np.min(np.linalg.eigvalsh(I)) < -1e-12 * max(1.0, np.max(np.abs(I))):
            raise ValueError("inertia must be positive semi-definite")
        c = np.asarray(self.com, dtype=float)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise ValueError(f"com must be 3 finite numbers, got {self.com!r}")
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
    """
    R = R_WO.matrix() if isinstance(R_WO, RotationMatrix) else np.asarray(R_WO, dtype=float)
    w = np.asarray(w_WO, dtype=float)
    g = np.asarray(gravity, dtype=float)
    m = obj.mass
    p = R @ np.asarray(obj.com)
    I_C = R @ np.asarray(obj.inertia) @ R.T
    P = _skew(p)
    Lambda = np.block([[I_C - m * P @ P, m * P], [-m * P, m * np.eye(3)]])
    centripetal = np.cross(w, np.cross(w, p))
    mu = np.concatenate([np.cross(w, I_C @ w) + m * np.cross(p, centripetal), m * centripetal])
    p_L = np.concatenate([-m * np.cross(p, g), -m * g])
    return Lambda, mu, p_L


def grasp_matrix(p_WO, grasp_points_W) -> np.ndarray:
    """G with W_O = G [W_1; ...; W_k]: wrenches [m; f] at the grasp points to one at O.

    G_i = [[1, [p_Gi - p_O]], [0, 1]]  (the moment of f_i about O added), world frame.

    Args:
        p_WO: The object frame's origin [m].
        grasp_points_W: The k grasp points [m].

    Returns:
        G, 6 x 6k.
    """
    p_WO = np.asarray(p_WO, dtype=float)
    blocks = []
    for p in np.atleast_2d(np.asarray(grasp_points_W, dtype=float)):
        G = np.eye(6)
        G[:3, 3:] = _skew(p - p_WO)
        blocks.append(G)
    return np.hstack(blocks)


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
    """
    W = np.asarray(wrench_O, dtype=float)
    points = np.atleast_2d(np.asarray(grasp_points_W, dtype=float))
    k = points.shape[0]
    if method == "equal":
        return np.tile(W / k, (k, 1))
    if method != "min_norm":
        raise ValueError(f"method must be one of {DISTRIBUTIONS}, got {method!r}")
    G = grasp_matrix(p_WO, points)
    W_G = G.T @ np.linalg.solve(G @ G.T, W)
    return np.array([G[:, 6 * i:6 * i + 6] @ W_G[6 * i:6 * i + 6] for i in range(k)])
