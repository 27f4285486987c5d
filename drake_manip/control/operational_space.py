# Operational space dynamic control (section 7.7): F = Lambda^ F' + mu^ + p^, tau = J^T F, with a null-space posture task.
"""Operational space dynamics and control (7.75-7.85, Fig 7.21).

In the coordinates x of a task (an end-effector position, pose, or chosen
axes; :class:`~drake_manip.control.task_space.OperationalTask`) the arm's dynamics are

.. math::  \\Lambda(q) \\ddot x + \\mu(q, \\dot q) + p(q) = F  \\qquad (7.76)

with the task inertia Lambda = (J M^-1 J^T)^-1 (equal to J^-T M J^-1 for a
square J, 7.79), mu = Jbar^T v(q, q') - Lambda J' q' (7.81) and p = Jbar^T g(q)
(7.82), Jbar = M^-1 J^T Lambda the dynamically consistent inverse of J
(Khatib 1987).  The model-based portion of the controller

.. math::  F = \\hat\\Lambda F' + \\hat\\mu + \\hat p, \\qquad
           \\tau = J^T F + N^T \\tau_0, \\quad N = I - \\bar J J  \\qquad (7.83)

makes every task axis a unit mass, 1 x'' = F' (7.84), which the servo of
:mod:`drake_manip.control.task_space` drives with F' = x''_d - k'_v e' - k'_p e (7.85).
On a redundant arm the null-space torque tau_0 = M^ a_0 + v^ + g^ runs a
joint posture task a_0 = -k'_p0 (q - q_0) - k'_v0 q' without disturbing the
task: J M^-1 N^T = 0.  Expanded, both terms together are

.. math::  \\tau = \\hat M a_0 + \\hat h + J^T \\hat\\Lambda (F' - \\dot J \\dot q - J a_0),
           \\qquad \\hat h = \\hat v + \\hat g,

which is what the systems compute: M^ a_0 + h^ in one pass of the control
model's inverse dynamics at the acceleration a_0 (Coriolis and centrifugal
terms, gravity, joint damping and springs with it), M^ itself only for one
solve M^-1 J^T, and Lambda (F' - ...) from the m x m inverse of J M^-1 J^T.

Near a singularity J M^-1 J^T loses rank.  Rotational and translational task
axes carry different units, so it is first made unit-free,
D J M^-1 J^T D with D = diag(d) (:func:`task_scaling`: a length scale on the
rotational axes taken from the matrix itself).  Its eigenvalues are the
squared singular values sigma_i^2 of the scaled, mass-weighted Jacobian
D J L^-T (M = L L^T); with r = sigma_min / sigma_max, a scale-free measure
(the inverse condition number), Lambda is regularized as
(J M^-1 J^T + delta^2 D^-2)^-1 with

    delta^2 = 0                                        for r >= r_0,
    delta^2 = r_0^2 sigma_max^2 (1 - (r / r_0)^2)^2     for r < r_0,

zero away from the singularity, smooth as it is entered, and bounding the
scaled Lambda's eigenvalues by 1 / (r_0^2 sigma_max^2) at it.  Torques are
then saturated at the control model's actuator effort limits.  (On
AutoDiffXd, delta^2 and D are computed from the values: their derivatives
are dropped, which is exact wherever delta^2 = 0.)

The controllers do not decompose the matrix at every step to find r.  With
A = D J M^-1 J^T D, tr(A) >= sigma_max^2 and tr(A^-1) >= 1 / sigma_min^2, so

    r^2 >= 1 / (tr(A) tr(A^-1)),

and whenever r_0^2 tr(A) tr(A^-1) <= 1 the damping is exactly zero and
Lambda = (J M^-1 J^T)^-1, the inverse the bound was computed from.  The
bound is at most a factor m^2 below r^2 (each trace is at most m times its
largest eigenvalue), so only where r < m r_0 (at worst) is the symmetric
eigendecomposition formed, which then gives delta^2 by the formula above:
the same regularization as :func:`operational_space_terms`, at the cost of
one m x m inverse per step.

A subset of the task axes can be force controlled (``force_axes``): there F'
is replaced by a commanded task force F_d, F = Lambda Omega F' + Omega_bar F_d
+ mu + p, for hybrid position/force control (Fig 7.28).
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.tree import MultibodyForces_
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from . import _linalg
from .._checks import check_positive, check_sampling_period
from ..robots.control_model import actuation_pseudoinverse, check_control_model
from .law_system import ControlLawSystem as ControlModel
from .servo import servo_gains
from .task_space import POSE_SIZE, OperationalTask, TaskFrame

__all__ = [
    "DEFAULT_SINGULARITY_THRESHOLD",
    "OperationalSpaceController",
    "OperationalSpaceController_",
    "OperationalSpaceDecoupling",
    "OperationalSpaceDecoupling_",
    "OperationalSpaceTerms",
    "effort_limits",
    "operational_space_terms",
    "singularity_damping",
    "task_scaling",
]

DEFAULT_SINGULARITY_THRESHOLD = 0.01
"""Default r_0: Lambda is regularized when sigma_min / sigma_max of D J L^-T drops below it."""


def _value(x):
    return x.value() if hasattr(x, "value") else x


def _values(a):
    a = np.asarray(a)
    if a.dtype != object:
        return a
    return np.vectorize(_value, otypes=[float])(a)


def singularity_damping(eigenvalues, threshold=DEFAULT_SINGULARITY_THRESHOLD) -> float:
    """delta^2 added to the scaled J M^-1 J^T before it is inverted (module docstring).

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
    if r2 >= t2:
        return 0.0
    return t2 * float(lam_max) * (1.0 - r2 / t2) ** 2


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
    w_rot = np.sqrt(np.sum(selection[:, :3] ** 2, axis=1))
    w_trans = np.sqrt(np.sum(selection[:, 3:] ** 2, axis=1))
    if not (np.any(w_rot > 0.0) and np.any(w_trans > 0.0)):
        return np.ones(selection.shape[0])
    diag = np.diag(Lambda_inv)
    tr_rot = (w_rot**2) @ diag / np.sum(w_rot**2)
    tr_trans = (w_trans**2) @ diag / np.sum(w_trans**2)
    if not (tr_rot > 0.0 and tr_trans > 0.0):
        return np.ones(selection.shape[0])
    return w_rot * np.sqrt(tr_trans / tr_rot) + w_trans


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


def _clamp(x, limit):
    out = np.array(x, copy=True)
    for i in range(len(out)):
        if limit[i] == np.inf:
            continue
        if _value(out[i]) > limit[i]:
            out[i] = out[i] * 0.0 + limit[i]
        elif _value(out[i]) < -limit[i]:
            out[i] = out[i] * 0.0 - limit[i]
    return out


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


def _picker(indices):
    """A function returning the entries ``indices`` of a list, as a sequence."""
    if indices == list(range(indices[0], indices[-1] + 1)):
        return operator.itemgetter(slice(indices[0], indices[-1] + 1))
    return lambda values: [values[i] for i in indices]


class _Law:
    """The control law shared by the decoupling and the full controller (one scalar type)."""

    def __init__(self, T, plant, task, *, posture, posture_kp, posture_kv, force_axes,
                 singularity_threshold, torque_limits):
        self.scalar = T is float
        self.plant = plant
        self.task = task
        self.frame = TaskFrame(plant, task)
        S = task.selection
        m = task.num_axes
        self.nq = plant.num_positions()
        self.nv = plant.num_velocities()
        self.posture = posture
        self.posture_kp, self.posture_kv = posture_kp, posture_kv
        self.has_posture = posture_kp is not None and self.nv > m
        if self.has_posture:
            # a_0 = G [q; v] + k'_p0 q_0 with G = [-diag(k'_p0), -diag(k'_v0)]: one product.
            self.posture_gain = np.hstack([-np.diag(posture_kp), -np.diag(posture_kv)])
            self.posture_offset = posture_kp * posture
        self.force_rows = np.asarray(force_axes, dtype=int)
        self.motion_mask = np.ones(m)
        self.motion_mask[self.force_rows] = 0.0
        self.threshold = singularity_threshold
        self.t2 = singularity_threshold * singularity_threshold
        self.limits = torque_limits
        self.saturate = torque_limits is not None and bool(np.any(np.isfinite(torque_limits)))
        if self.saturate:
            self.neg_limits = -torque_limits
        self.forces = MultibodyForces_[T](plant)
        self.zero_v = np.zeros(self.nv)
        self.w_rot = np.sqrt(np.sum(S[:, :3] ** 2, axis=1))
        self.w_trans = np.sqrt(np.sum(S[:, 3:] ** 2, axis=1))
        self.mixed = bool(np.any(self.w_rot > 0.0) and np.any(self.w_trans > 0.0))
        self.blocks = None
        if self.mixed:  # weights of the block means in task_scaling
            self.w_rot2 = self.w_rot**2 / np.sum(self.w_rot**2)
            self.w_trans2 = self.w_trans**2 / np.sum(self.w_trans**2)
            if self.frame.rows is not None:
                self.blocks = ([i for i in range(m) if self.w_rot[i] > 0.0],
                               [i for i in range(m) if self.w_trans[i] > 0.0])
                self.pick_rot, self.pick_trans = (_picker(rows) for rows in self.blocks)
                self.n_rot, self.n_trans = (len(rows) for rows in self.blocks)
        self.ones = np.ones(m)
        self.eye = np.eye(m)

    def _scaling(self, diag):
        """d of :func:`task_scaling` from the diagonal of J M^-1 J^T (floats)."""
        if not self.mixed:
            return self.ones
        if self.blocks is not None:
            L2 = self._rotation_scale_squared(diag.tolist())
            return self.ones if L2 is None else np.where(self.w_rot > 0.0, math.sqrt(L2), 1.0)
        tr_rot = self.w_rot2 @ diag
        tr_trans = self.w_trans2 @ diag
        if not (tr_rot > 0.0 and tr_trans > 0.0):
            return self.ones
        return self.w_rot * math.sqrt(tr_trans / tr_rot) + self.w_trans

    def _rotation_scale_squared(self, diag):
        """L^2 of :func:`task_scaling` for axis-aligned rows, from the diagonal (a list), or None for d = 1."""
        s_rot, s_trans = sum(self.pick_rot(diag)), sum(self.pick_trans(diag))
        if not (s_rot > 0.0 and s_trans > 0.0):
            return None
        return (s_trans * self.n_rot) / (s_rot * self.n_trans)

    def _regularized_solve(self, Lambda_inv, r):
        """Lambda r with Lambda = (J M^-1 J^T + delta^2 D^-2)^-1 (floats).

        delta^2 = 0 whenever r_0^2 tr(A) tr(A^-1) <= 1 for the scaled
        A = D J M^-1 J^T D: tr(A) >= lambda_max and tr(A^-1) >= 1 / lambda_min,
        so the bound proves sigma_min / sigma_max >= r_0, and then
        Lambda r = (J M^-1 J^T)^-1 r needs one inverse and no
        eigendecomposition.  Only where the bound cannot prove it (r < m r_0
        at worst) is the symmetric eigendecomposition formed that gives
        delta^2 exactly (module docstring).  A zero diagonal entry (a task
        axis the arm cannot move at all) goes to the eigendecomposition
        directly.
        """
        diag = Lambda_inv.diagonal().tolist()
        L2 = d2 = None
        if self.blocks is not None:  # axis-aligned rotational and translational rows
            s_rot, s_trans = sum(self.pick_rot(diag)), sum(self.pick_trans(diag))
            if s_rot > 0.0 and s_trans > 0.0:
                L2 = (s_trans * self.n_rot) / (s_rot * self.n_trans)
        elif self.mixed:
            d2 = self._scaling(np.array(diag)) ** 2
        if min(diag) > 0.0:
            inverse = _linalg.inv(Lambda_inv)
            inv_diag = inverse.diagonal().tolist()
            if L2 is not None:  # tr(D A D) = L^2 s_rot + s_trans
                trace = L2 * s_rot + s_trans
                inv_trace = sum(self.pick_rot(inv_diag)) / L2 + sum(self.pick_trans(inv_diag))
            elif d2 is not None:
                trace = float(d2 @ np.array(diag))
                inv_trace = float(np.array(inv_diag) @ (1.0 / d2))
            else:
                trace, inv_trace = sum(diag), sum(inv_diag)
            if min(inv_diag) > 0.0 and trace * inv_trace * self.t2 <= 1.0:
                return inverse @ r
        if L2 is not None:
            d = np.where(self.w_rot > 0.0, math.sqrt(L2), 1.0)
        elif d2 is not None:
            d = np.sqrt(d2)
        else:
            lam, U = _linalg.eigh(Lambda_inv)
            delta2 = singularity_damping(lam, self.threshold)
            return U @ ((U.T @ r) / (lam + delta2))
        lam, U = _linalg.eigh(Lambda_inv * (d[:, None] * d))
        delta2 = singularity_damping(lam, self.threshold)
        return d * (U @ ((U.T @ (d * r)) / (lam + delta2)))

    def posture_acceleration(self, x, q_posture):
        """a_0 = k'_p0 (q_0 - q) - k'_v0 q' (floats or AutoDiffXd)."""
        if q_posture is self.posture:
            a0 = self.posture_gain @ x
            a0 += self.posture_offset
            return a0
        return self.posture_kp * (q_posture - x[:self.nq]) - self.posture_kv * x[self.nq:]

    def torque(self, c, J6, A6, f_prime, q_posture, task_force, x=None):
        """tau = M a_0 + h + J^T Lambda (F' - J' v - J a_0) [+ J^T F_force], saturated."""
        if self.scalar:
            return self._torque_float(c, J6, A6, f_prime, q_posture, task_force, x)
        plant = self.plant
        J = self.frame.select(J6)
        r = f_prime * self.motion_mask if len(self.force_rows) else f_prime
        r = r - self.frame.select(A6)
        M = plant.CalcMassMatrix(c)
        plant.CalcForceElementsContribution(c, self.forces)
        tau = plant.CalcInverseDynamics(c, self.zero_v, self.forces)
        if self.has_posture:
            x = plant.GetPositionsAndVelocities(c)
            a0 = self.posture_kp * (q_posture - x[:self.nq]) - self.posture_kv * x[self.nq:]
            tau = tau + M @ a0
            r = r - J @ a0
        Lambda_inv = J @ _cholesky_solve(M, J.T)
        d = self._scaling(_values(np.diag(Lambda_inv)))
        scaled = Lambda_inv * np.outer(d, d)
        delta2 = singularity_damping(np.linalg.eigvalsh(_values(scaled)), self.threshold)
        F = d * _cholesky_solve(scaled + delta2 * self.eye, d * r)
        if task_force is not None:
            F = F + task_force
        tau = tau + J.T @ F
        if self.saturate:
            tau = _clamp(tau, self.limits)
        return tau

    def _torque_float(self, c, J6, A6, f_prime, q_posture, task_force, x):
        # M^ a_0 + h^ in one inverse-dynamics pass; M^ only for M^-1 J^T (one solve).
        plant = self.plant
        J = self.frame.select(J6)
        r = f_prime * self.motion_mask if len(self.force_rows) else f_prime
        r = r - self.frame.select(A6)
        M = plant.CalcMassMatrix(c)
        plant.CalcForceElementsContribution(c, self.forces)
        if self.has_posture:
            if x is None:
                x = plant.GetPositionsAndVelocities(c)
            a0 = self.posture_acceleration(x, q_posture)
            tau = plant.CalcInverseDynamics(c, a0, self.forces)
            r -= J @ a0
        else:
            tau = plant.CalcInverseDynamics(c, self.zero_v, self.forces)
        F = self._regularized_solve(J @ _linalg.solve(M, J.T), r)
        if task_force is not None:
            F += task_force
        tau += F @ J
        if self.saturate:
            np.minimum(np.maximum(tau, self.neg_limits, out=tau), self.limits, out=tau)
        return tau


def _check_task(task):
    task = OperationalTask() if task is None else task
    if not isinstance(task, OperationalTask):
        raise ValueError(f"task must be an OperationalTask, got {type(task).__name__}")
    return task


def _resolve_force_axes(task, force_axes):
    if force_axes is None or len(force_axes) == 0:
        return ()
    rows = []
    for a in force_axes:
        if isinstance(a, str):
            if a not in task.labels:
                raise ValueError(f"force_axes entry {a!r} is not an axis of the task {task.labels}")
            rows.append(task.labels.index(a))
        elif isinstance(a, (int, np.integer)) and 0 <= a < task.num_axes:
            rows.append(int(a))
        else:
            raise ValueError(
                f"force_axes must name axes of the task {task.labels} or index them "
                f"(0..{task.num_axes - 1}), got {a!r}")
    if len(set(rows)) != len(rows):
        raise ValueError(f"force_axes must not repeat an axis, got {force_axes!r}")
    return tuple(rows)


def _resolve_torque_limits(control_model, torque_limits):
    nv = control_model.num_velocities()
    if torque_limits is None:
        return None
    if isinstance(torque_limits, str):
        if torque_limits != "model":
            raise ValueError(f"torque_limits must be 'model', None or {nv} positive numbers, got {torque_limits!r}")
        return effort_limits(control_model)
    limits = np.asarray(torque_limits, dtype=float)
    if limits.ndim == 0:
        limits = np.full(nv, float(limits))
    if limits.shape != (nv,) or np.any(~(limits > 0.0)):
        raise ValueError(f"torque_limits must be 'model', None or {nv} positive numbers, got {torque_limits!r}")
    return limits


def _resolve_posture(control_model, posture, posture_omega, posture_zeta, posture_kp, posture_kv):
    nq, nv = control_model.num_positions(), control_model.num_velocities()
    if posture_omega is None and posture_kp is None:
        return None, None, None
    if nq != nv:
        raise ValueError(
            f"a posture task needs num_positions() == num_velocities(), the control model has {nq} and {nv}")
    kp, kv, _ = servo_gains(nv, omega=posture_omega, zeta=posture_zeta, kp=posture_kp, kv=posture_kv)
    if posture is None:
        posture = control_model.GetPositions(control_model.CreateDefaultContext())
    posture = np.asarray(posture, dtype=float)
    if posture.shape != (nq,) or not np.all(np.isfinite(posture)):
        raise ValueError(f"posture must be {nq} finite joint positions, got {posture!r}")
    return posture, kp, kv


def _common_args(control_model, task, posture, posture_omega, posture_zeta, posture_kp,
                 posture_kv, force_axes, singularity_threshold, torque_limits, sampling_period):
    check_control_model(control_model)
    task = _check_task(task)
    task.find_frame(control_model)
    if task.num_axes > control_model.num_velocities():
        raise ValueError(
            f"task has {task.num_axes} axes but the control model only {control_model.num_velocities()} "
            "velocities; choose fewer axes")
    posture, kp0, kv0 = _resolve_posture(control_model, posture, posture_omega, posture_zeta,
                                         posture_kp, posture_kv)
    threshold = check_positive("singularity_threshold", singularity_threshold)
    if threshold >= 1.0:
        raise ValueError(f"singularity_threshold must be in (0, 1), got {singularity_threshold!r}")
    return dict(task=task, posture=posture, posture_kp=kp0, posture_kv=kv0,
                force_axes=_resolve_force_axes(task, force_axes),
                singularity_threshold=threshold,
                torque_limits=_resolve_torque_limits(control_model, torque_limits),
                sampling_period=check_sampling_period(sampling_period))


class _OutputsMixin:
    """Ports shared by both systems: posture and force inputs, torque outputs."""

    def _declare_common(self, T, control_model, args, inputs_ticket_extra=()):
        self._args = args
        self._T = T
        nq, nv = control_model.num_positions(), control_model.num_velocities()
        self._law = _Law(T, control_model, args["task"], posture=args["posture"],
                         posture_kp=args["posture_kp"], posture_kv=args["posture_kv"],
                         force_axes=args["force_axes"],
                         singularity_threshold=args["singularity_threshold"],
                         torque_limits=args["torque_limits"])
        self._posture_port = self.DeclareVectorInputPort("desired_posture", nq)
        k = len(args["force_axes"])
        self._force_port = self.DeclareVectorInputPort("desired_force", k) if k else None
        self._Binv = (actuation_pseudoinverse(control_model)
                      if control_model.num_actuators() else None)
        if self._Binv is not None and np.array_equal(self._Binv, np.eye(nv)):
            self._Binv_is_identity = True
        else:
            self._Binv_is_identity = False
        self._period = args["sampling_period"]
        if self._period is None:
            # The output port's own cache holds tau; actuation reads it from there.
            tickets = {self.all_input_ports_ticket()}
            self._tau_port = self.DeclareVectorOutputPort(
                "generalized_force", nv, self._calc_tau, prerequisites_of_calc=tickets)
            if self._Binv is not None:
                self._u_port = self.DeclareVectorOutputPort(
                    "actuation", self._Binv.shape[0], self._copy_u, prerequisites_of_calc=tickets)
        else:
            self._held_tau = self.DeclareDiscreteState(nv)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
            # The first sample is taken when the simulation is initialized, so the held torque
            # is the law's from the start (not zero until the first periodic update).
            self.DeclareInitializationDiscreteUpdateEvent(self._update)
            self._tau_port = self.DeclareStateOutputPort("generalized_force", self._held_tau)
            if self._Binv is not None:
                self._held_u = self.DeclareDiscreteState(self._Binv.shape[0])
                self._u_port = self.DeclareStateOutputPort("actuation", self._held_u)

    def get_input_port_desired_posture(self):
        return self._posture_port

    def get_input_port_desired_force(self):
        if self._force_port is None:
            raise RuntimeError("this controller has no force_axes, hence no desired_force input")
        return self._force_port

    def get_output_port_generalized_force(self):
        return self._tau_port

    def get_output_port_actuation(self):
        if self._Binv is None:
            raise RuntimeError("the control model has no actuators, hence no actuation output")
        return self._u_port

    @property
    def task(self):
        """The :class:`~drake_manip.control.task_space.OperationalTask`."""
        return self._args["task"]

    @property
    def sampling_period(self):
        return self._period

    @property
    def torque_limits(self):
        """Per-velocity torque limits, or None."""
        limits = self._args["torque_limits"]
        return None if limits is None else limits.copy()

    def _posture_and_force(self, context):
        law = self._law
        q0 = None
        if law.has_posture:
            q0 = (self._posture_port.Eval(context) if self._posture_port.HasValue(context)
                  else law.posture)
        F = None
        if self._force_port is not None:
            Fd = self._force_port.Eval(context)
            F = np.zeros(law.task.num_axes, dtype=Fd.dtype)
            F[law.force_rows] = Fd
        return q0, F

    def _calc_tau(self, context, output):
        output.SetFromVector(self._tau(context))

    def _copy_u(self, context, output):
        tau = self._tau_port.Eval(context)
        output.SetFromVector(tau if self._Binv_is_identity else self._Binv @ tau)

    def _update(self, context, discrete_state):
        tau = self._tau(context)
        discrete_state.get_mutable_vector(self._held_tau).SetFromVector(tau)
        if self._Binv is not None:
            discrete_state.get_mutable_vector(self._held_u).SetFromVector(
                tau if self._Binv_is_identity else self._Binv @ tau)


_COMMON_DOC_ARGS = """
            posture: Default posture q_0 of the null-space task (default: the
                control model's default positions); ``desired_posture``
                overrides it when connected.
            posture_omega: Closed-loop frequency of the posture task [rad/s]
                (default 5); None together with ``posture_kp=None`` turns the
                posture task off.
            posture_zeta: Its damping ratio (default 1).
            posture_kp, posture_kv: Unit-mass posture gains instead of omega.
            force_axes: Task axes (labels or indices) under force control: F'
                is ignored there and the ``desired_force`` input (one entry per
                force axis, in task coordinates, N or N m) is applied instead.
            singularity_threshold: r_0 in (0, 1) of the Lambda regularization.
            torque_limits: ``"model"`` (default: the control model's actuator
                effort limits), None (no saturation), or per-velocity limits.
            sampling_period: None for a continuous law, else the period [s] of
                a sampled controller whose torque is held between samples.
"""


@TemplateSystem.define("OperationalSpaceDecoupling_", T_list=[float, AutoDiffXd])
def OperationalSpaceDecoupling_(T):
    class Impl(LeafSystem_[T], ControlModel, _OutputsMixin):
        __doc__ = """Operational-space decoupling, the model-based portion of Fig 7.21 (7.83).

            F = Lambda^ F' + mu^ + p^,   tau = J^T F + N^T (M^ a_0 + h^)

        with Lambda = (J M^-1 J^T + delta^2 I)^-1, delta^2 > 0 only near
        singularities, and the null-space posture acceleration
        a_0 = -k'_p0 (q - q_0) - k'_v0 q'.  With a perfect control model and no
        saturation every task axis is a unit mass: x'' = F' (7.84).

        .. pydrake_system::

            name: OperationalSpaceDecoupling
            input_ports:
            - estimated_state
            - commanded_acceleration
            - desired_posture (optional)
            - desired_force (with force_axes)
            output_ports:
            - generalized_force
            - actuation (with actuators)

        Args:
            control_model: A finalized MultibodyPlant giving M^, J, h^.
            task: The :class:`~drake_manip.control.task_space.OperationalTask` (default:
                the position of ``end_effector``); commanded_acceleration has
                its m entries.""" + _COMMON_DOC_ARGS

        def _construct(self, control_model, task=None, *, posture=None, posture_omega=5.0,
                       posture_zeta=1.0, posture_kp=None, posture_kv=None, force_axes=(),
                       singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD,
                       torque_limits="model", sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            args = _common_args(control_model, task, posture, posture_omega, posture_zeta,
                                posture_kp, posture_kv, force_axes, singularity_threshold,
                                torque_limits, sampling_period)
            nx = control_model.num_positions() + control_model.num_velocities()
            self._state = self.DeclareVectorInputPort("estimated_state", nx)
            self._declare_control_model(control_model, self._state)
            self._accel = self.DeclareVectorInputPort("commanded_acceleration", args["task"].num_axes)
            self._declare_common(T, control_model, args)

        def _construct_copy(self, other, converter=None):
            a = other._args
            Impl._construct(
                self, other._control_model.ToScalarType[T](), a["task"], posture=a["posture"],
                posture_omega=None, posture_kp=a["posture_kp"], posture_kv=a["posture_kv"],
                force_axes=a["force_axes"], singularity_threshold=a["singularity_threshold"],
                torque_limits=a["torque_limits"], sampling_period=a["sampling_period"],
                converter=converter)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_commanded_acceleration(self):
            return self._accel

        def _tau(self, context):
            c = self._control_context(context)
            _, J6, A6 = self._law.frame.kinematics(c)
            q0, F = self._posture_and_force(context)
            return self._law.torque(c, J6, A6, self._accel.Eval(context), q0, F)

    return Impl


OperationalSpaceDecoupling = OperationalSpaceDecoupling_[None]


@TemplateSystem.define("OperationalSpaceController_", T_list=[float, AutoDiffXd])
def OperationalSpaceController_(T):
    class Impl(LeafSystem_[T], ControlModel, _OutputsMixin):
        __doc__ = """Operational space dynamic control (Fig 7.21): task servo and decoupling in one system.

            F' = S A_d - k'_v S (V_WE - V_d) - k'_p S e              (7.85)
            F  = Lambda^ F' + mu^ + p^,  tau = J^T F + N^T tau_0     (7.83)

        e = [e_o; p_WP - p_d] with e_o the rotation vector of R_WE R_WD^T;
        the same law as a :class:`~drake_manip.control.task_space.TaskKinematics`,
        :class:`~drake_manip.control.task_space.TaskSpaceServo` and
        :class:`OperationalSpaceDecoupling` wired together, evaluated in one
        system (one kinematics pass per step).

        .. pydrake_system::

            name: OperationalSpaceController
            input_ports:
            - estimated_state
            - X_WE_desired
            - V_WE_desired (optional, zero)
            - A_WE_desired (optional, zero)
            - desired_posture (optional)
            - desired_force (with force_axes)
            output_ports:
            - generalized_force
            - actuation (with actuators)
            - task_error

        ``task_error`` is [e; e'] on the task's m axes (S e and S (V_WE - V_d)).

        Args:
            control_model: A finalized MultibodyPlant giving M^, J, h^.
            task: The :class:`~drake_manip.control.task_space.OperationalTask` (default:
                the position of ``end_effector``).
            omega: Task-space closed-loop frequency per axis [rad/s] (7.27).
            zeta: Task-space damping ratio (default 1, 7.28).
            kp, kv: Unit-mass task gains k'_p, k'_v instead of omega.""" + _COMMON_DOC_ARGS

        def _construct(self, control_model, task=None, *, omega=None, zeta=1.0, kp=None,
                       kv=None, posture=None, posture_omega=5.0, posture_zeta=1.0,
                       posture_kp=None, posture_kv=None, force_axes=(),
                       singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD,
                       torque_limits="model", sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            args = _common_args(control_model, task, posture, posture_omega, posture_zeta,
                                posture_kp, posture_kv, force_axes, singularity_threshold,
                                torque_limits, sampling_period)
            m = args["task"].num_axes
            self._kp, self._kv, _ = servo_gains(m, omega=omega, zeta=zeta, kp=kp, kv=kv)
            self._nkv = -self._kv
            nx = control_model.num_positions() + control_model.num_velocities()
            self._state = self.DeclareVectorInputPort("estimated_state", nx)
            self._declare_control_model(control_model, self._state)
            self._pose_d = self.DeclareVectorInputPort("X_WE_desired", POSE_SIZE)
            self._velocity_d = self.DeclareVectorInputPort("V_WE_desired", 6)
            self._acceleration_d = self.DeclareVectorInputPort("A_WE_desired", 6)
            self._declare_common(T, control_model, args)
            self._error_port = self.DeclareVectorOutputPort(
                "task_error", 2 * m, self._calc_error,
                prerequisites_of_calc={self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            a = other._args
            Impl._construct(
                self, other._control_model.ToScalarType[T](), a["task"], kp=other._kp,
                kv=other._kv, posture=a["posture"], posture_omega=None,
                posture_kp=a["posture_kp"], posture_kv=a["posture_kv"],
                force_axes=a["force_axes"], singularity_threshold=a["singularity_threshold"],
                torque_limits=a["torque_limits"], sampling_period=a["sampling_period"],
                converter=converter)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_X_WE_desired(self):
            return self._pose_d

        def get_input_port_V_WE_desired(self):
            return self._velocity_d

        def get_input_port_A_WE_desired(self):
            return self._acceleration_d

        def get_output_port_task_error(self):
            return self._error_port

        @property
        def gains(self):
            """The unit-mass task gains (k'_p, k'_v) per task axis."""
            return self._kp.copy(), self._kv.copy()

        def _desired_velocity(self, context):
            return (self._velocity_d.Eval(context) if self._velocity_d.HasValue(context)
                    else None)

        def _calc_error(self, context, output):
            law = self._law
            c = self._control_context(context)
            X, J6, _ = law.frame.kinematics(c)
            e, edot = law.frame.errors(X, J6, self._control_model.GetVelocities(c),
                                       self._pose_d.Eval(context), self._desired_velocity(context))
            output.SetFromVector(np.concatenate([e, edot]))

        def _tau(self, context):
            law = self._law
            c = self._control_context(context)
            X, J6, A6 = law.frame.kinematics(c)
            x = self._control_model.GetPositionsAndVelocities(c)
            e, edot = law.frame.errors(X, J6, x[law.nq:], self._pose_d.Eval(context),
                                       self._desired_velocity(context))
            f = self._nkv * edot
            f -= self._kp * e
            if self._acceleration_d.HasValue(context):
                f += law.frame.select(self._acceleration_d.Eval(context))
            q0, F = self._posture_and_force(context)
            return law.torque(c, J6, A6, f, q0, F, x)

    return Impl


OperationalSpaceController = OperationalSpaceController_[None]
