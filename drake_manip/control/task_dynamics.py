# The operational-space dynamics of a task (7.76-7.82): Lambda, mu, p, the dynamically consistent inverse, regularized near singularities.
"""Operational-space dynamics (7.76-7.82).

In the coordinates x of a task (:class:`~drake_manip.control.operational_task.OperationalTask`)
the arm's dynamics are

.. math::  \\Lambda(q) \\ddot x + \\mu(q, \\dot q) + p(q) = F  \\qquad (7.76)

with the task inertia Lambda = (J M^-1 J^T)^-1 (7.79), mu = Jbar^T v(q, q') -
Lambda J' q' (7.81) and p = Jbar^T g(q) (7.82), Jbar = M^-1 J^T Lambda the
dynamically consistent inverse of J (Khatib 1987).

Near a singularity J M^-1 J^T loses rank.  It is first made unit-free,
A = D J M^-1 J^T D with D = diag(d) (:func:`task_scaling`); with
r = sigma_min / sigma_max of the scaled, mass-weighted Jacobian (the square
roots of A's eigenvalue ratio), Lambda is regularized as
(J M^-1 J^T + delta^2 D^-2)^-1 with

    delta^2 = 0                                        for r >= r_0,
    delta^2 = r_0^2 sigma_max^2 (1 - (r / r_0)^2)^2     for r < r_0

(:func:`singularity_damping`): zero away from the singularity, smooth as it is
entered, bounding the scaled Lambda's eigenvalues by 1 / (r_0^2 sigma_max^2).
Since r^2 >= 1 / (tr(A) tr(A^-1)), the controllers form the eigenvalues only
where r_0^2 tr(A) tr(A^-1) > 1.  On AutoDiffXd, delta^2 and D are computed from
the values (their derivatives are dropped, which is exact where delta^2 = 0).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.tree import MultibodyForces_

from ._elementwise import singularity_window
from .operational_task import TaskFrame

__all__ = [
    "DEFAULT_SINGULARITY_THRESHOLD",
    "OperationalSpaceTerms",
    "effort_limits",
    "operational_space_terms",
    "singularity_damping",
    "task_scaling",
]

DEFAULT_SINGULARITY_THRESHOLD = 0.01
"""Default r_0: Lambda is regularized when sigma_min / sigma_max of D J L^-T drops below it."""


def _value(x):
    """The float value of a float or AutoDiffXd scalar."""
    return x.value() if hasattr(x, "value") else x


def _values(a):
    """The float values of a float or AutoDiffXd array."""
    a = np.asarray(a)
    if a.dtype != object:
        return a
    return np.vectorize(_value, otypes=[float])(a)


def singularity_damping(eigenvalues, threshold=DEFAULT_SINGULARITY_THRESHOLD) -> float:
    """delta^2 = r_0^2 sigma_max^2 (1 - (r / r_0)^2)^2 for r < r_0, else 0 (module docstring).

    Args:
        eigenvalues: Eigenvalues sigma_i^2 of D J M^-1 J^T D (floats, ascending).
        threshold: r_0 in (0, 1): the inverse condition number sigma_min /
            sigma_max below which damping starts.

    Returns:
        delta^2 >= 0 (0 away from singularities).
    """
    lam_min = eigenvalues[0]
    lam_max = eigenvalues[-1]
    if not lam_max > 0.0:
        return 1.0  # J = 0: nothing to invert; any positive damping keeps the solve defined.
    r2 = max(float(lam_min), 0.0) / float(lam_max)
    t2 = threshold * threshold
    return t2 * float(lam_max) * singularity_window(r2, t2)


def task_scaling(Lambda_inv, selection) -> np.ndarray:
    """Per-axis scale d making D J M^-1 J^T D free of units (D = diag(d)).

    Rotational task axes (rad) and translational ones (m) carry different
    units: rotational entries of J M^-1 J^T are in 1/(kg m^2), translational
    ones in 1/kg.  A rotational axis is scaled by the length
    L = sqrt(mean translational diagonal / mean rotational diagonal) of the
    current J M^-1 J^T, a translational axis by 1, so the eigenvalue ratio of
    D J M^-1 J^T D does not change with the units or with the ratio of the
    wrist's to the arm's inertia, only with how close J is to losing rank.
    A task with only one kind of axis gets d = 1.

    Args:
        Lambda_inv: J M^-1 J^T (float values), m x m.
        selection: The task's selection matrix S, m x 6.

    Returns:
        d, length m.
    """
    if isinstance(selection, np.ndarray) and selection.dtype == np.float64:
        w_rot, w_trans, mixed = _axis_weights(selection.shape, selection.tobytes())
    else:
        w_rot, w_trans, mixed = _axis_weights_of(selection)
    if not mixed:
        return np.ones(selection.shape[0])
    diag = np.diag(Lambda_inv)
    tr_rot = (w_rot**2) @ diag / np.sum(w_rot**2)
    tr_trans = (w_trans**2) @ diag / np.sum(w_trans**2)
    if not (tr_rot > 0.0 and tr_trans > 0.0):
        return np.ones(selection.shape[0])
    return w_rot * np.sqrt(tr_trans / tr_rot) + w_trans


def _axis_weights_of(selection):
    """(w_rot, w_trans, mixed): each task axis's rotational and translational weight, and whether
    the task has both kinds of axis."""
    w_rot = np.sqrt(np.sum(selection[:, :3] ** 2, axis=1))
    w_trans = np.sqrt(np.sum(selection[:, 3:] ** 2, axis=1))
    return w_rot, w_trans, bool(np.any(w_rot > 0.0) and np.any(w_trans > 0.0))


@functools.lru_cache(maxsize=64)
def _axis_weights(shape, data):
    """:func:`_axis_weights_of` a float selection matrix given by its shape and bytes, kept."""
    w_rot, w_trans, mixed = _axis_weights_of(np.frombuffer(data, dtype=np.float64).reshape(shape))
    w_rot.setflags(write=False)
    w_trans.setflags(write=False)
    return w_rot, w_trans, mixed


def _cholesky_solve(A, B):
    """Solves A X = B for symmetric positive definite A; works on object (AutoDiffXd) arrays."""
    n = A.shape[0]
    L = np.zeros_like(A)
    for j in range(n):
        s = A[j, j] - L[j, :j] @ L[j, :j]
        L[j, j] = np.sqrt(s) if A.dtype != object else s ** 0.5
        for i in range(j + 1, n):
            L[i, j] = (A[i, j] - L[i, :j] @ L[j, :j]) / L[j, j]
    vector = B.ndim == 1
    Y = np.array(B, copy=True).reshape(n, -1)
    for i in range(n):  # forward substitution L Y = B
        Y[i] = (Y[i] - L[i, :i] @ Y[:i]) / L[i, i]
    for i in reversed(range(n)):  # back substitution L^T X = Y
        Y[i] = (Y[i] - L[i + 1:, i] @ Y[i + 1:]) / L[i, i]
    return Y.ravel() if vector else Y


def effort_limits(plant) -> np.ndarray:
    """Per-velocity torque limits from the plant's actuators (inf where none).

    Args:
        plant: A finalized MultibodyPlant.

    Returns:
        Array of length num_velocities(): each actuated single-DOF joint's
        actuator effort limit, inf for unactuated velocities.
    """
    limits = np.full(plant.num_velocities(), np.inf)
    for index in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(index)
        joint = actuator.joint()
        for k in range(joint.num_velocities()):
            limits[joint.velocity_start() + k] = actuator.effort_limit()
    return limits


@dataclass(frozen=True)
class OperationalSpaceTerms:
    """The operational space dynamics of one task at one state (7.76-7.82).

    Attributes:
        J: Task Jacobian S J_V, m x n.
        Jdot_v: J' q', m.
        M: Joint-space mass matrix, n x n.
        h: v(q, q') + g(q): Coriolis/centrifugal, gravity, damping and springs, n.
        g: g(q) = -tau_g(q), the gravity part of h, n.
        Lambda_inv: J M^-1 J^T, m x m.
        Lambda: (Lambda_inv + delta^2 D^-2)^-1, the task inertia (7.79), m x m.
        damping: delta^2 (0 away from singularities).
        scaling: d of :func:`task_scaling` (D = diag(d)).
        Jbar: M^-1 J^T Lambda, the dynamically consistent inverse, n x m.
        N: I - Jbar J, the null-space projector, n x n (its transpose acts on torques).
        mu: Jbar^T (h - g) - Lambda J' q' (7.81), m.
        p: Jbar^T g (7.82), m.
    """

    J: np.ndarray
    Jdot_v: np.ndarray
    M: np.ndarray
    h: np.ndarray
    g: np.ndarray
    Lambda_inv: np.ndarray
    Lambda: np.ndarray
    damping: float
    scaling: np.ndarray
    Jbar: np.ndarray
    N: np.ndarray
    mu: np.ndarray
    p: np.ndarray

    def force(self, commanded_acceleration) -> np.ndarray:
        """F = Lambda F' + mu + p (7.83) for a task acceleration F'."""
        return self.Lambda @ np.asarray(commanded_acceleration) + self.mu + self.p

    def torque(self, commanded_acceleration, null_space_torque=None) -> np.ndarray:
        """tau = J^T F + N^T tau_0."""
        tau = self.J.T @ self.force(commanded_acceleration)
        if null_space_torque is not None:
            tau = tau + self.N.T @ np.asarray(null_space_torque)
        return tau


def _bias_and_gravity(plant, context, forces):
    """(h, g) with h = C v - tau_g + (damping, springs) and g = -tau_g."""
    plant.CalcForceElementsContribution(context, forces)
    h = plant.CalcInverseDynamics(context, np.zeros(plant.num_velocities()), forces)
    return h, -plant.CalcGravityGeneralizedForces(context)


def operational_space_terms(plant, context, task, *,
                            singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD):
    """Computes Lambda, mu, p, Jbar and N of ``task`` at the state in ``context``.

    This is the analysis counterpart of :class:`OperationalSpaceDecoupling`
    (it forms every matrix); use it to inspect the task dynamics or to combine
    the task inertias of several arms (Fig 7.20).  It works on float and on
    AutoDiffXd plants (then the regularization's delta^2 and D are taken from
    the values, as in the controllers).

    Args:
        plant: A finalized MultibodyPlant.
        context: Its Context with q and v set.
        task: An :class:`~drake_manip.control.task_space.OperationalTask`.
        singularity_threshold: r_0 of the regularization.

    Returns:
        An :class:`OperationalSpaceTerms`.
    """
    S = task.selection
    _, J6, A6 = TaskFrame(plant, task).kinematics(context)
    J, Jdot_v = S @ J6, S @ A6
    M = plant.CalcMassMatrix(context)
    T = type(M.flat[0]) if M.dtype == object else float
    h, g = _bias_and_gravity(plant, context, MultibodyForces_[T](plant))
    m = S.shape[0]
    if T is float:
        Minv_JT = np.linalg.solve(M, J.T)
    else:
        Minv_JT = _cholesky_solve(M, J.T)
    Lambda_inv = J @ Minv_JT
    Lambda_inv = 0.5 * (Lambda_inv + Lambda_inv.T)
    d = task_scaling(_values(Lambda_inv), S)
    if T is float:
        lam, U = np.linalg.eigh(Lambda_inv * np.outer(d, d))
        delta2 = singularity_damping(lam, singularity_threshold)
        Lambda = np.outer(d, d) * ((U / (lam + delta2)) @ U.T)
    else:
        scaled = Lambda_inv * np.outer(d, d)
        delta2 = singularity_damping(np.linalg.eigvalsh(_values(scaled)), singularity_threshold)
        Lambda = np.outer(d, d) * _cholesky_solve(scaled + delta2 * np.eye(m),
                                                  np.eye(m).astype(object))
    Jbar = Minv_JT @ Lambda
    N = np.eye(M.shape[0]) - Jbar @ J
    mu = Jbar.T @ (h - g) - Lambda @ Jdot_v
    p = Jbar.T @ g
    return OperationalSpaceTerms(J=J, Jdot_v=Jdot_v, M=M, h=h, g=g, Lambda_inv=Lambda_inv,
                                 Lambda=Lambda, damping=delta2, scaling=d, Jbar=Jbar, N=N, mu=mu, p=p)
