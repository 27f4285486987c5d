# The operational-space control law (7.83) at one state, and the options both operational-space systems check once.
"""The law of the operational-space systems (7.83, Fig 7.21, Fig 7.28).

.. math::  \\tau = \\hat M a_0 + \\hat h + J^T \\big(\\hat\\Lambda (\\Omega F' - \\dot J \\dot q - J a_0)
           + \\bar\\Omega F_d\\big), \\qquad a_0 = -k'_{p0} (q - q_0) - k'_{v0} \\dot q

is F = Lambda^ F' + mu^ + p^, tau = J^T F + N^T tau_0 (7.83) with the
null-space torque tau_0 = M^ a_0 + h^ expanded (h = v + g), so that M^ a_0 + h^
is one pass of the control model's inverse dynamics and M^ is used only in
M^-1 J^T.  Lambda is regularized near singularities
(:mod:`drake_manip.control.task_dynamics`); singular task directions are
blended out and their joint motion damped, with a joint-speed guard
(:mod:`drake_manip.control.singularity`); a joint-limit avoidance joins a_0 in
the null space and a guard outside it keeps the joints inside their limits
(:mod:`drake_manip.control.joint_limits`); the torque is then saturated at the
torque limits.  Away from singularities and limits the law is exactly (7.83).
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant_
from pydrake.multibody.tree import MultibodyForces_

from . import _linalg
from .._checks import check_positive, check_sampling_period
from ..robots.control_model import check_control_model
from .operational_task import OperationalTask, TaskFrame, as_task, task_rows
from .servo import servo_gains
from ._elementwise import clamp
from .joint_limits import JointLimitHandling, JointLimitTerms, mid_range_posture
from .singularity import SingularDirections, SingularityHandling
from .task_dynamics import (DEFAULT_SINGULARITY_THRESHOLD, _cholesky_solve, _values, effort_limits,
                            singularity_damping)

__all__ = ["OperationalSpaceLaw", "OperationalSpaceOptions"]


def _resolve_torque_limits(control_model, torque_limits):
    nv = control_model.num_velocities()
    message = f"torque_limits must be 'model', None or {nv} positive numbers, got {torque_limits!r}"
    if torque_limits is None:
        return None
    if isinstance(torque_limits, str):
        if torque_limits != "model":
            raise ValueError(message)
        return effort_limits(control_model)
    limits = np.asarray(torque_limits, dtype=float)
    if limits.ndim == 0:
        limits = np.full(nv, float(limits))
    if limits.shape != (nv,) or np.any(~(limits > 0.0)):
        raise ValueError(message)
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
        posture = mid_range_posture(control_model)
    posture = np.asarray(posture, dtype=float)
    if posture.shape != (nq,) or not np.all(np.isfinite(posture)):
        raise ValueError(f"posture must be {nq} finite joint positions, got {posture!r}")
    return posture, kp, kv


_AXIS_SAMPLES = 4


def _check_movable_axes(control_model, task):
    """Refuses a task direction that no joint moves at any of a few configurations (the message names it)."""
    frame = TaskFrame(control_model, task)
    context = control_model.CreateDefaultContext()
    lower, upper = control_model.GetPositionLowerLimits(), control_model.GetPositionUpperLimits()
    low = np.where(np.isfinite(lower), lower, -math.pi)
    high = np.where(np.isfinite(upper), upper, math.pi)
    rng = np.random.default_rng(0)
    blocks, scale = [], 0.0
    for k in range(_AXIS_SAMPLES):
        if k:
            control_model.SetPositions(context, low + (high - low) * rng.uniform(0.05, 0.95, low.shape))
        J6 = frame.kinematics(context)[1]
        scale = max(scale, float(np.max(np.abs(J6), initial=0.0)))
        blocks.append(frame.select(J6))
    U, s, _ = np.linalg.svd(np.hstack(blocks))
    if s.size == task.num_axes and s[-1] > 1e-9 * scale:
        return
    u = U[:, -1]
    axes = [task.labels[i] for i in range(task.num_axes) if abs(u[i]) > 0.3]
    raise ValueError(
        f"task axis {' + '.join(axes)} of frame {task.frame!r} cannot be moved by the control "
        f"model's joints (its Jacobian row is zero at {_AXIS_SAMPLES} configurations across the "
        "joint ranges); leave it out of the task's axes")


@dataclass(frozen=True)
class OperationalSpaceOptions:
    """The checked settings of an operational-space system (its constructor's arguments).

    Attributes:
        task: The :class:`~drake_manip.control.operational_task.OperationalTask`.
        posture: q_0 of the null-space posture task, or None without one.
        posture_kp: k'_p0 per joint [1/s^2], or None.
        posture_kv: k'_v0 per joint [1/s], or None.
        force_axes: Row indices of the force-controlled task axes.
        singularity_threshold: r_0 of the Lambda regularization.
        torque_limits: Per-velocity torque limits, or None.
        sampling_period: None (continuous) or the period [s].
        singularity_handling: The
            :class:`~drake_manip.control.singularity.SingularityHandling`, or None.
        joint_limits: The :class:`~drake_manip.control.joint_limits.JointLimitHandling`,
            or None.
    """

    task: OperationalTask
    posture: np.ndarray | None
    posture_kp: np.ndarray | None
    posture_kv: np.ndarray | None
    force_axes: tuple
    singularity_threshold: float
    torque_limits: np.ndarray | None
    sampling_period: float | None
    singularity_handling: SingularityHandling | None = None
    joint_limits: JointLimitHandling | None = None

    @classmethod
    def check(cls, control_model, task=None, *, posture=None, posture_omega=5.0, posture_zeta=1.0,
              posture_kp=None, posture_kv=None, force_axes=(),
              singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD, torque_limits="model",
              sampling_period=None, singularity_handling="default",
              joint_limits="model") -> "OperationalSpaceOptions":
        """Checks the arguments of an operational-space system against its control model.

        Args:
            control_model: The finalized MultibodyPlant the law evaluates.
            task: The task (default: the position of ``end_effector``).
            posture: q_0 (default: the middle of each joint's range where both
                limits are finite, else the default position).
            posture_omega: Posture-task frequency [rad/s]; None with
                ``posture_kp=None``: no posture task.
            posture_zeta: Its damping ratio.
            posture_kp: k'_p0 instead of omega.
            posture_kv: k'_v0 instead of omega.
            force_axes: Labels or indices of the force-controlled task axes.
            singularity_threshold: r_0 in (0, 1).
            torque_limits: ``"model"``, None, or per-velocity limits.
            sampling_period: None or a period [s].
            singularity_handling: ``"default"``, None (off) or a
                :class:`~drake_manip.control.singularity.SingularityHandling`.
            joint_limits: ``"model"`` (the control model's position limits), None
                (off) or a :class:`~drake_manip.control.joint_limits.JointLimitHandling`.

        Raises:
            ValueError: An argument is invalid (the message names it).
        """
        check_control_model(control_model)
        task = as_task(task)
        task.find_frame(control_model)
        nv = control_model.num_velocities()
        if task.num_axes > nv:
            raise ValueError(
                f"task has {task.num_axes} axes but the control model only {nv} velocities; "
                "choose fewer axes")
        _check_movable_axes(control_model, task)
        posture, kp0, kv0 = _resolve_posture(control_model, posture, posture_omega, posture_zeta,
                                             posture_kp, posture_kv)
        threshold = check_positive("singularity_threshold", singularity_threshold)
        if threshold >= 1.0:
            raise ValueError(f"singularity_threshold must be in (0, 1), got {singularity_threshold!r}")
        return cls(task=task, posture=posture, posture_kp=kp0, posture_kv=kv0,
                   force_axes=task_rows(task, force_axes), singularity_threshold=threshold,
                   torque_limits=_resolve_torque_limits(control_model, torque_limits),
                   sampling_period=check_sampling_period(sampling_period),
                   singularity_handling=SingularityHandling.resolve(singularity_handling),
                   joint_limits=_resolve_joint_limits(control_model, joint_limits))


def _resolve_joint_limits(control_model, joint_limits):
    handling = JointLimitHandling.resolve(joint_limits)
    if handling is None or control_model.num_positions() != control_model.num_velocities():
        return None
    lower, upper = control_model.GetPositionLowerLimits(), control_model.GetPositionUpperLimits()
    return handling if np.any(np.isfinite(lower)) or np.any(np.isfinite(upper)) else None


def _picker(indices):
    """A function returning the entries ``indices`` of a list, as a sequence."""
    if indices == list(range(indices[0], indices[-1] + 1)):
        return operator.itemgetter(slice(indices[0], indices[-1] + 1))
    return lambda values: [values[i] for i in indices]


class OperationalSpaceLaw:
    """The torque (7.83) of one task on one control model (float or AutoDiffXd).

    Args:
        plant: The control model, of the scalar type the law computes in.
        options: The :class:`OperationalSpaceOptions`.
    """

    def __init__(self, plant, options):
        self.plant = plant
        self.task = task = options.task
        self.frame = TaskFrame(plant, task)
        m = task.num_axes
        self.nq, self.nv = plant.num_positions(), plant.num_velocities()
        self.posture = options.posture
        self.posture_kp = options.posture_kp
        self.has_posture = options.posture_kp is not None and self.nv > m
        if self.has_posture:  # a_0 = G [q; v] + k'_p0 q_0, G = [-diag(k'_p0), -diag(k'_v0)]
            self.posture_gain = np.hstack([-np.diag(options.posture_kp), -np.diag(options.posture_kv)])
            self.posture_offset = options.posture_kp * options.posture
        self.force_rows = np.asarray(options.force_axes, dtype=int)
        self.motion_mask = np.ones(m)
        self.motion_mask[self.force_rows] = 0.0
        self.has_force_rows = bool(len(self.force_rows))
        self.threshold = options.singularity_threshold
        self.t2 = self.threshold * self.threshold
        self.limits = options.torque_limits
        saturate = self.limits is not None and bool(np.any(np.isfinite(self.limits)))
        is_float = isinstance(plant, MultibodyPlant_[float])
        self.forces = MultibodyForces_[float if is_float else AutoDiffXd](plant)
        self.zero_v = np.zeros(self.nv)
        # The float fast path: the trace bound and LAPACK kernels; AutoDiffXd: Cholesky on objects.
        self.solve = _linalg.solve if is_float else _cholesky_solve
        self.lambda_times = self._lambda_times_float if is_float else self._lambda_times_autodiff
        self.saturate = (lambda tau: clamp(tau, self.limits)) if saturate else (lambda tau: tau)
        self._init_scaling(task.selection)
        handling = options.singularity_handling
        self.singular = None if handling is None else SingularDirections(handling, self.mixed)
        self.task_force = (self._exact if self.singular is None else
                           self._handled_float if is_float else self._handled_autodiff)
        self.joint_limits = (None if options.joint_limits is None else
                             JointLimitTerms(plant, options.joint_limits))
        if self.singular is not None:
            self.probe_context = plant.CreateDefaultContext()
        self.has_null_space = self.nv > m
        self.is_float = is_float
        self.watches_state = self.singular is not None or self.joint_limits is not None

    def _init_scaling(self, S):
        """Weights of the block means of :func:`~drake_manip.control.task_dynamics.task_scaling`."""
        m = S.shape[0]
        self.w_rot = np.sqrt(np.sum(S[:, :3] ** 2, axis=1))
        self.w_trans = np.sqrt(np.sum(S[:, 3:] ** 2, axis=1))
        self.mixed = bool(np.any(self.w_rot > 0.0) and np.any(self.w_trans > 0.0))
        self.blocks = None
        if self.mixed:
            self.w_rot2 = self.w_rot**2 / np.sum(self.w_rot**2)
            self.w_trans2 = self.w_trans**2 / np.sum(self.w_trans**2)
            if self.frame.rows is not None:  # axis-aligned rows: block sums over Python floats
                self.blocks = ([i for i in range(m) if self.w_rot[i] > 0.0],
                               [i for i in range(m) if self.w_trans[i] > 0.0])
                self.pick_rot, self.pick_trans = (_picker(rows) for rows in self.blocks)
                self.n_rot, self.n_trans = (len(rows) for rows in self.blocks)
        self.ones = np.ones(m)
        self.eye = np.eye(m)

    def torque(self, c, J6, A6, f_prime, q_posture, task_force, x=None):
        """tau of (7.83) at the control-model Context ``c``.

        Args:
            c: The control model's Context (q, v of the estimated state).
            J6: The task frame's spatial Jacobian (6 x nv) at ``c``.
            A6: Its bias J6' v (6).
            f_prime: F', the commanded task acceleration (m).
            q_posture: q_0 of the posture task (ignored without one).
            task_force: Omega_bar F_d on the force rows (m, zero elsewhere), or None.
            x: [q; v] of ``c`` if the caller has it.
        """
        plant = self.plant
        J = self.frame.select(J6)                              # J = S J_V, the task Jacobian
        if self.has_force_rows:
            f_prime = f_prime * self.motion_mask               # Omega F' (force rows: 0)
        r = f_prime - self.frame.select(A6)                    # Omega F' - J' q'
        M = plant.CalcMassMatrix(c)                            # M^
        plant.CalcForceElementsContribution(c, self.forces)    # gravity, joint damping, springs
        if x is None and (self.has_posture or self.watches_state):
            x = plant.GetPositionsAndVelocities(c)
        xl = None
        if self.watches_state:                                 # [q; v] as floats, for the per-step tests
            xl = x.tolist() if self.is_float else _values(x).tolist()
        a0 = self.zero_v
        if self.has_posture:
            a0 = self.posture_acceleration(c, q_posture, x)    # a_0 = -k'_p0 (q - q_0) - k'_v0 q'
        outside = None
        if self.joint_limits is not None:
            zones = self.joint_limits.accelerations(xl)        # None outside every zone
            if zones is not None:
                avoid, outside = zones                         # a_a in the null space, a_g outside it
                if avoid is not None and self.has_null_space:
                    a0 = a0 + avoid
        if a0 is not self.zero_v:
            r -= J @ a0                                        # ... - J a_0
        tau = plant.CalcInverseDynamics(c, a0, self.forces)   # M^ a_0 + h^ (h = v + g + damping)
        Minv_JT = self.solve(M, J.T)
        F = self.task_force(J @ Minv_JT, r, J, x, Minv_JT, xl)  # Lambda^ (...), Lambda^-1 = J M^-1 J^T (7.79)
        if task_force is not None:
            F += task_force                                    # + Omega_bar F_d (Fig 7.28)
        tau += F @ J                                           # + J^T F (7.83)
        if self.singular is not None and self.singular.engaged > 0.0:
            outside = self._speed_guard(x, outside)
        if outside is not None:
            tau += M @ outside                                 # + M^ (a_g + a_v): limit and speed guards
        return self.saturate(tau)                              # |tau_i| <= effort limit

    def _speed_guard(self, x, outside):
        """``outside`` plus the speed guard, scaled by 1 - min_i w_i (zero away from singularities)."""
        engaged = self.singular.engaged
        if engaged > 0.0:
            speed = self.singular.speed_acceleration(x[self.nq:])
            if speed is not None:
                speed = engaged * speed
                outside = speed if outside is None else outside + speed
        return outside

    def probe_minv_jt_solve(self, J):
        """M^-1 J^T at the probe's q (floats)."""
        M = _values(self.plant.CalcMassMatrix(self.probe_context))
        return np.linalg.solve(M, J.T)

    def _exact(self, Lambda_inv, r, J, x, Minv_JT, xl=None):
        """Lambda r of (7.83) without the singular-direction handling."""
        return self.lambda_times(Lambda_inv, r)

    def _handled_float(self, Lambda_inv, r, J, x, Minv_JT, xl):
        """Lambda r with the singular directions handled (:mod:`~drake_manip.control.singularity`), floats.

        Where the trace bound proves every ratio at least r_high (r_s while a
        joint is faster than v_1), this is (J M^-1 J^T)^-1 r as without the
        handling.
        """
        return self._lambda_times_float(Lambda_inv, r, self.singular.bound2(xl[self.nq:]), (J, x, Minv_JT))

    def _handled(self, lam, U, d, r, J, x, Minv_JT):
        """The handled force from the eigen-decomposition of A (values), with the exit test."""
        delta2 = singularity_damping(lam, self.threshold)
        Ud = _values(U.T @ (d * r)) if r.dtype == object else U.T @ (d * r)
        xv = _values(x)
        w = self.singular.weights(lam, Ud, d, U, _values(Minv_JT), self._probe_ratios(xv, d),
                                  float(np.max(np.abs(xv[self.nq:]), initial=0.0)))
        return self.singular.force(lam, U, d, r, J @ x[self.nq:], delta2, w)

    def _probe_ratios(self, x, d):
        """r_i at q + step along a joint direction: a function of that direction (floats)."""
        plant, c = self.plant, self.probe_context
        q = x[:self.nq]

        def ratios(direction):
            plant.SetPositions(c, q + direction)
            J = _values(self.frame.select(self.frame.kinematics(c)[1]))
            A = J @ self.probe_minv_jt_solve(J) * np.outer(d, d)
            lam = np.linalg.eigvalsh(0.5 * (A + A.T))
            return np.sqrt(np.maximum(lam, 0.0) / lam[-1]) if lam[-1] > 0.0 else np.zeros_like(lam)

        return ratios

    def _handled_autodiff(self, Lambda_inv, r, J, x, Minv_JT, xl):
        """As :meth:`_handled_float` on AutoDiffXd: D, U, lambda and the weights from the values."""
        values = _values(Lambda_inv)
        d = self._scaling(values.diagonal())
        lam, U = np.linalg.eigh(values * np.outer(d, d))
        if lam[0] >= self.singular.bound2(xl[self.nq:]) * lam[-1]:
            self.singular.engaged = 0.0
            return self._lambda_times_autodiff(Lambda_inv, r)
        return self._handled(lam, U, d, r, J, x, Minv_JT)

    def posture_acceleration(self, c, q_posture, x=None):
        """a_0 = k'_p0 (q_0 - q) - k'_v0 q' as G [q; v] + k'_p0 q_0."""
        if x is None:
            x = self.plant.GetPositionsAndVelocities(c)
        a0 = self.posture_gain @ x
        a0 += self.posture_offset if q_posture is self.posture else self.posture_kp * q_posture
        return a0

    def _rotation_scale(self, diag):
        """(L^2, s_rot, s_trans) of the axis-aligned rows from diag(J M^-1 J^T) (a list); L^2 None for d = 1."""
        s_rot, s_trans = sum(self.pick_rot(diag)), sum(self.pick_trans(diag))
        if not (s_rot > 0.0 and s_trans > 0.0):
            return None, s_rot, s_trans
        return (s_trans * self.n_rot) / (s_rot * self.n_trans), s_rot, s_trans

    def _scaling(self, diag):
        """d of :func:`~drake_manip.control.task_dynamics.task_scaling` from diag(J M^-1 J^T) (floats)."""
        if not self.mixed:
            return self.ones
        if self.blocks is not None:
            L2 = self._rotation_scale(diag.tolist())[0]
            return self.ones if L2 is None else np.where(self.w_rot > 0.0, math.sqrt(L2), 1.0)
        tr_rot = self.w_rot2 @ diag
        tr_trans = self.w_trans2 @ diag
        if not (tr_rot > 0.0 and tr_trans > 0.0):
            return self.ones
        return self.w_rot * math.sqrt(tr_trans / tr_rot) + self.w_trans

    def _lambda_times_autodiff(self, Lambda_inv, r):
        """Lambda r, Lambda = (J M^-1 J^T + delta^2 D^-2)^-1, on AutoDiffXd (delta^2, D from values)."""
        d = self._scaling(_values(np.diag(Lambda_inv)))
        scaled = Lambda_inv * np.outer(d, d)
        delta2 = singularity_damping(np.linalg.eigvalsh(_values(scaled)), self.threshold)
        return d * _cholesky_solve(scaled + delta2 * self.eye, d * r)

    def _lambda_times_float(self, Lambda_inv, r, bound2=None, handled=None):
        """Lambda r on floats: delta^2 = 0 without an eigendecomposition where the trace bound proves it.

        With A = D J M^-1 J^T D, r_0^2 tr(A) tr(A^-1) <= 1 proves sigma_min /
        sigma_max >= r_0, and then Lambda r = (J M^-1 J^T)^-1 r.  Elsewhere (and
        where a diagonal entry is zero) the eigendecomposition gives delta^2.
        With ``handled`` = (J, x, M^-1 J^T) the bound is taken at r_high
        (``bound2`` = r_high^2) and the eigendecomposition goes to the
        singular-direction handling.
        """
        diag = Lambda_inv.diagonal().tolist()
        L2 = d2 = None
        if self.blocks is not None:
            L2, s_rot, s_trans = self._rotation_scale(diag)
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
            if min(inv_diag) > 0.0 and trace * inv_trace * (bound2 or self.t2) <= 1.0:
                if handled is not None:
                    self.singular.engaged = 0.0
                return inverse @ r
        if L2 is not None:
            d = np.where(self.w_rot > 0.0, math.sqrt(L2), 1.0)
        elif d2 is not None:
            d = np.sqrt(d2)
        else:
            lam, U = _linalg.eigh(Lambda_inv)
            if handled is not None:
                return self._handled(lam, U, self.ones, r, *handled)
            delta2 = singularity_damping(lam, self.threshold)
            return U @ ((U.T @ r) / (lam + delta2))
        lam, U = _linalg.eigh(Lambda_inv * (d[:, None] * d))
        if handled is not None:
            return self._handled(lam, U, d, r, *handled)
        delta2 = singularity_damping(lam, self.threshold)
        return d * (U @ ((U.T @ (d * r)) / (lam + delta2)))
