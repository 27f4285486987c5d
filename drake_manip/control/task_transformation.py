# Task transformation (Fig 7.3, 7.4): end-effector goals to joint goals by inverse kinematics or resolved motion rate.
"""From an end-effector motion x_d(t) to the joint motion q_d(t) a joint servo tracks.

Fig 7.3, control with inverse kinematics: x_d -> inverse kinematics -> q_d
-> joint servo.  :class:`InverseKinematicsTransformation` solves
f(q_d) = x_d with Drake's ``InverseKinematics`` at every sample, warm-started
at (and drawn towards) the previous solution so that it stays on one branch
(elbow up or down).

Fig 7.4, linearized kinematics (resolved motion rate control, Whitney 1972):

.. math::

    \\delta x = x_d - f(q), \\qquad \\delta q = J^{-1}(q)\\, \\delta x
    \\quad (7.1, 7.2), \\qquad q_d = q + \\delta q

:class:`ResolvedMotionRateTransformation` evaluates it from the measured q,
with J^-1 replaced by the damped least-squares inverse
J^T (J J^T + lambda^2 I)^-1 near singularities.  The damping is scale-free:
lambda = lambda_max sigma_max w(sigma_min / sigma_max) with the smooth window
w(r) = (1 - (r / r_0)^2)^2 for r < r_0 and 0 beyond, so it depends on the
inverse condition number of J, not on the arm's size or units, it is zero
(the exact J^-1) away from singularities, and |delta q| <= |delta x| /
(2 lambda) at a singular configuration.

Both output ``desired_state`` [q_d; v_d] for a joint servo, with
v_d = J^+(q) x'_d when the task velocity is given.  The task is the position
p_WE of an end-effector frame E in the world, or a chosen subset of its axes
(two for a planar arm).  Drake's ``DifferentialInverseKinematicsIntegrator``
is the third way, compared in :mod:`drake_manip.figures.task_space_commands`.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractValue
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, inv
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.tree import Frame_, JacobianWrtVariable
from pydrake.solvers import SnoptSolver, Solve, SolverOptions
from pydrake.systems.framework import LeafSystem, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import (check_array, check_nonnegative, check_period, check_positive, check_result,
                       check_sampling_period)
from ..robots.control_model import check_control_model
from ._elementwise import singularity_window
from .law_system import ControlLawSystem

__all__ = [
    "InverseKinematicsTransformation",
    "PositionToPose",
    "ResolvedMotionRateTransformation",
    "ResolvedMotionRateTransformation_",
    "damped_pseudoinverse",
]


def singularity_damping(singular_values, damping: float, threshold: float) -> float:
    """The damping lambda of the damped least-squares inverse, from a scale-free measure.

    lambda = damping * sigma_max * w(r), r = sigma_min / sigma_max (the inverse
    condition number), w(r) = (1 - (r / threshold)^2)^2 for r < threshold, else 0:
    continuous with a continuous slope, zero away from singularities.

    Args:
        singular_values: Singular values of J, any order.
        damping: lambda_max / sigma_max, the relative damping at a singularity.
        threshold: r_0, the inverse condition number below which damping starts.
    """
    s = np.asarray(singular_values, dtype=float)
    s_max = float(s.max()) if s.size else 0.0
    if s_max <= 0.0 or damping == 0.0:
        return 0.0
    r = float(s.min()) / s_max
    return damping * s_max * singularity_window(r * r, threshold * threshold)


def damped_pseudoinverse(J, damping: float = 0.1, threshold: float = 0.1):
    """J^T (J J^T + lambda^2 I)^-1 with lambda of :func:`singularity_damping`.

    Computed from the SVD J = U S V^T as V diag(sigma / (sigma^2 + lambda^2)) U^T;
    with lambda = 0 and a full-rank square J it is J^-1 (7.2).

    Args:
        J: The m x n Jacobian.
        damping: lambda_max / sigma_max, the relative damping at a singularity.
        threshold: r_0, the inverse condition number below which damping starts.

    Returns:
        ``(J_plus, lambda)``.

    Raises:
        ValueError: ``J`` not a finite non-empty matrix, ``damping`` or ``threshold`` negative
            or not finite, or a J_plus that overflows (a singular value near the float range's
            edge with no damping).
    """
    J = check_array("J", J)
    if J.ndim != 2 or J.size == 0:
        raise ValueError(f"J must be a non-empty m x n matrix, got shape {J.shape}")
    damping = check_nonnegative("damping", damping, owner="damped_pseudoinverse")
    threshold = check_nonnegative("threshold", threshold, owner="damped_pseudoinverse")
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        J_plus, lam = _damped_pseudoinverse(J, damping, threshold)
    return check_result("J_plus", J_plus, {"J": J}), lam


def _damped_pseudoinverse(J: np.ndarray, damping: float, threshold: float):
    """:func:`damped_pseudoinverse` of a checked float J, as the laws evaluate it at every step."""
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    lam = singularity_damping(s, damping, threshold)
    gains = np.divide(s, s * s + lam * lam, out=np.zeros_like(s), where=s > 0.0)
    return (Vt.T * gains) @ U.T, lam


_ORIGIN = np.zeros(3)
_ORIGIN.setflags(write=False)


def _axes(axes):
    try:
        a = tuple(int(i) for i in axes)
    except (TypeError, ValueError):
        raise ValueError(f"axes must be a sequence of world axes among 0, 1, 2, got {axes!r}") from None
    if not a or len(set(a)) != len(a) or any(i not in (0, 1, 2) for i in a):
        raise ValueError(f"axes must be distinct world axes among 0, 1, 2, got {axes!r}")
    return a


def _frame(plant, frame, name="frame_E"):
    """The index of ``frame`` after checking that it is a Frame of ``plant``."""
    if not isinstance(frame, (Frame_[float], Frame_[AutoDiffXd])):
        raise ValueError(f"{name} must be a Frame of the plant, got {type(frame).__name__}")
    if frame.GetParentPlant() is not plant:
        raise ValueError(f"{name} '{frame.name()}' is not a frame of this plant")
    return frame.index()


def _check_square(plant):
    nq, nv = plant.num_positions(), plant.num_velocities()
    if nq != nv:
        raise ValueError(f"plant must have num_positions() == num_velocities(), got {nq} and {nv}")
    return nq


@TemplateSystem.define("ResolvedMotionRateTransformation_", T_list=[float, AutoDiffXd])
def ResolvedMotionRateTransformation_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Resolved motion rate control, q_d = q + J^+(q) (x_d - f(q)) (Fig 7.4, 7.1, 7.2).

        x = S p_WE is the position of frame E in the world on the selected
        ``axes``; J = S J_v the matching rows of its translational Jacobian;
        J^+ the damped least-squares inverse of :func:`damped_pseudoinverse`.
        Output ``desired_state`` = [q + J^+ (x_d - f(q)); J^+ x'_d] (v_d = 0
        when ``v_WE_desired`` is not connected).

        With AutoDiffXd the damping lambda is evaluated on the values (its
        derivative is left out); away from singularities lambda = 0 and the
        derivatives are exact.

        .. pydrake_system::

            name: ResolvedMotionRateTransformation
            input_ports:
            - estimated_state
            - p_WE_desired
            - v_WE_desired (optional)
            output_ports:
            - desired_state

        Args:
            plant: Finalized MultibodyPlant of the arm (nq = nv).
            frame_E: The end-effector Frame of ``plant``.
            axes: World axes of p_WE that are controlled (default all three;
                (0, 2) for an arm moving in the world x-z plane).
            damping: lambda_max / sigma_max at a singularity (0: the plain
                pseudo-inverse, unbounded near singularities).
            singularity_threshold: Inverse condition number r_0 below which
                the damping starts.
            sampling_period: None for a continuous law; else the period [s]
                at which q_d is computed and held (first at initialization).

        Raises:
            ValueError: Bad plant, frame, axes, damping or period.

        Example::

            rmrc = builder.AddSystem(ResolvedMotionRateTransformation(
                control_model, control_model.GetFrameByName("end_effector"), axes=(0, 2)))
            builder.Connect(plant.get_state_output_port(), rmrc.get_input_port_estimated_state())
            builder.Connect(path.get_output_port(), rmrc.get_input_port_p_WE_desired())
            builder.Connect(rmrc.get_output_port_desired_state(), joint_servo.get_input_port_desired_state())
        """

        def _construct(self, plant, frame_E, *, axes=(0, 1, 2), damping=0.1,
                       singularity_threshold=0.1, sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(plant, name="plant")
            n = _check_square(plant)
            self._frame_index = _frame(plant, frame_E)
            self._axes = _axes(axes)
            self._rows = list(self._axes)
            self._damping = check_nonnegative("damping", damping)
            self._threshold = check_positive("singularity_threshold", singularity_threshold)
            self._period = check_sampling_period(sampling_period)
            self._n = n
            self._args = dict(axes=self._axes, damping=self._damping,
                              singularity_threshold=self._threshold, sampling_period=self._period)
            self._estimated_state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._p_desired = self.DeclareVectorInputPort("p_WE_desired", 3)
            self._v_desired = self.DeclareVectorInputPort("v_WE_desired", 3)
            self._declare_control_model(plant, self._estimated_state)
            self._frame_E = plant.get_frame(self._frame_index)
            self._declare_law_output("desired_state", 2 * n, self._period)

        def _construct_copy(self, other, converter=None):
            model = other._control_model.ToScalarType[T]()
            Impl._construct(self, model, model.get_frame(other._frame_index),
                            converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._estimated_state

        def get_input_port_p_WE_desired(self):
            return self._p_desired

        def get_input_port_v_WE_desired(self):
            return self._v_desired

        def get_output_port_desired_state(self):
            return self._law_port

        @property
        def axes(self):
            return self._axes

        @property
        def damping(self):
            return self._damping

        @property
        def singularity_threshold(self):
            return self._threshold

        def task(self, context):
            """(x, J) of the selected axes at the context's estimated state."""
            plant, plant_context = self._control_model, self._control_context(context)
            W = plant.world_frame()
            p = plant.CalcPointsPositions(plant_context, self._frame_E, _ORIGIN, W)[:, 0]
            J = plant.CalcJacobianTranslationalVelocity(
                plant_context, JacobianWrtVariable.kV, self._frame_E, _ORIGIN, W, W)
            rows = self._rows
            return p[rows], J[rows, :]

        def _pseudoinverse(self, J):
            if T is float:
                return _damped_pseudoinverse(J, self._damping, self._threshold)[0]
            s = np.linalg.svd(ExtractValue(J), compute_uv=False)
            lam = singularity_damping(s, self._damping, self._threshold)
            m = J.shape[0]
            return J.T @ inv(J @ J.T + (lam * lam) * np.eye(m))

        def _law(self, context):
            n, rows = self._n, self._rows
            x, J = self.task(context)
            J_plus = self._pseudoinverse(J)
            q = self._estimated_state.Eval(context)[:n]
            dx = self._p_desired.Eval(context)[rows] - x
            q_d = q + J_plus @ dx
            if self._v_desired.HasValue(context):
                v_d = J_plus @ self._v_desired.Eval(context)[rows]
            else:
                v_d = 0.0 * q_d
            return np.concatenate([q_d, v_d])

    return Impl


ResolvedMotionRateTransformation = ResolvedMotionRateTransformation_[None]


class InverseKinematicsTransformation(LeafSystem):
    """Inverse kinematics at a sampling rate: f(q_d) = x_d (Fig 7.3).

    At initialization and at every sample it solves, with Drake's ``InverseKinematics``,

        min_q |q - q_prev|^2  subject to  S p_WE(q) = S p_WE_desired,
        joint limits,

    starting from the previous solution q_prev, and holds
    ``desired_state`` = [q_d; J^+(q_d) x'_d] until the next sample.  A sample
    whose problem has no solution (a goal out of reach) keeps the previous
    q_d and counts a failure (:meth:`failures`, periodic samples only).  Float only: the solver
    works on doubles.

    .. pydrake_system::

        name: InverseKinematicsTransformation
        input_ports:
        - p_WE_desired
        - v_WE_desired (optional)
        output_ports:
        - desired_state

    Args:
        plant, frame_E, axes: As for :class:`ResolvedMotionRateTransformation`.
        sampling_period: The period [s] of the solves (default 10 ms).
        initial_positions: The first initial guess, solved from at
            initialization, and q_d while no solve has succeeded (default:
            the plant's default positions); give the robot's starting
            configuration to pick its branch.
        position_tolerance: Allowed |S (p_WE - p_WE_desired)| per axis [m].

    Raises:
        ValueError: Bad plant, frame, axes, period, positions or tolerance.
    """

    def __init__(self, plant, frame_E, *, axes=(0, 1, 2), sampling_period=0.01,
                 initial_positions=None, position_tolerance=0.0):
        super().__init__()
        check_control_model(plant, name="plant")
        n = _check_square(plant)
        self._plant, self._n = plant, n
        self._frame_E = plant.get_frame(_frame(plant, frame_E))
        self._axes = _axes(axes)
        self._period = check_period("sampling_period", sampling_period,
                                    owner="InverseKinematicsTransformation")
        self._tolerance = check_nonnegative("position_tolerance", position_tolerance)
        if initial_positions is None:
            q0 = plant.GetPositions(plant.CreateDefaultContext())
        else:
            q0 = np.asarray(initial_positions, dtype=float)
            if q0.shape != (n,) or not np.all(np.isfinite(q0)):
                raise ValueError(f"initial_positions must be {n} finite numbers, got {initial_positions!r}")
        self._q0 = q0
        # Tighter than SNOPT's default 1e-6, so that f(q_d) = x_d to ~1e-9 m.
        self._solver_options = SolverOptions()
        self._solver_options.SetOption(SnoptSolver().solver_id(), "Major feasibility tolerance",
                                       1e-10)
        self._p_desired = self.DeclareVectorInputPort("p_WE_desired", 3)
        self._v_desired = self.DeclareVectorInputPort("v_WE_desired", 3)
        self._held = self.DeclareDiscreteState(np.concatenate([q0, np.zeros(n)]))
        self._failures = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._sample)
        self._output = self.DeclareStateOutputPort("desired_state", self._held)

    def get_input_port_p_WE_desired(self):
        return self._p_desired

    def get_input_port_v_WE_desired(self):
        return self._v_desired

    def get_output_port_desired_state(self):
        return self._output

    @property
    def sampling_period(self):
        return self._period

    @property
    def axes(self):
        return self._axes

    def failures(self, context) -> int:
        """How many samples found no solution so far (in this system's ``context``)."""
        return int(context.get_discrete_state(self._failures).get_value()[0])

    def solve(self, p_desired, q_guess):
        """One inverse-kinematics solve; returns (success, q).

        Args:
            p_desired: The desired p_WE [m] (only the controlled axes matter).
            q_guess: Initial guess and the q the cost draws the solution to.
        """
        ik = InverseKinematics(self._plant, with_joint_limits=True)
        lower, upper = np.full(3, -np.inf), np.full(3, np.inf)
        rows = list(self._axes)
        p = np.asarray(p_desired, dtype=float)
        lower[rows], upper[rows] = p[rows] - self._tolerance, p[rows] + self._tolerance
        ik.AddPositionConstraint(self._frame_E, np.zeros(3), self._plant.world_frame(), lower, upper)
        prog = ik.get_mutable_prog()
        prog.AddQuadraticErrorCost(np.eye(self._n), q_guess, ik.q())
        result = Solve(prog, q_guess, self._solver_options)
        return result.is_success(), result.GetSolution(ik.q())

    def _hold_solution(self, context, discrete_state) -> bool:
        """Holds [q_d; v_d] solved from the previous q_d (kept on failure); True on success."""
        n, rows = self._n, list(self._axes)
        q_prev = context.get_discrete_state(self._held).get_value()[:n].copy()
        ok, q = self.solve(self._p_desired.Eval(context), q_prev)
        if not ok:
            q = q_prev
        v = np.zeros(n)
        if self._v_desired.HasValue(context):
            plant = self._plant
            plant_context = plant.CreateDefaultContext()
            plant.SetPositions(plant_context, q)
            W = plant.world_frame()
            J = plant.CalcJacobianTranslationalVelocity(
                plant_context, JacobianWrtVariable.kV, self._frame_E, np.zeros(3), W, W)[rows, :]
            v = damped_pseudoinverse(J)[0] @ self._v_desired.Eval(context)[rows]
        discrete_state.get_mutable_vector(self._held).SetFromVector(np.concatenate([q, v]))
        return ok

    def _initialize(self, context, discrete_state):
        # The first sample, at initialization; the periodic sample at t = 0 counts its failure.
        self._hold_solution(context, discrete_state)

    def _sample(self, context, discrete_state):
        failures = self.failures(context)
        if not self._hold_solution(context, discrete_state):
            failures += 1
        discrete_state.get_mutable_vector(self._failures).SetFromVector([failures])


class PositionToPose(LeafSystem):
    """The pose X_WE = (I, p_WE) of a desired position, for Drake's pose-input systems.

    Drake's ``DifferentialInverseKinematicsIntegrator`` takes the desired
    end-effector pose as an abstract ``RigidTransform``; this block makes one
    from a position, with the identity orientation (select the translational
    axes in the integrator's velocity flag).  Float only.

    .. pydrake_system::

        name: PositionToPose
        input_ports:
        - p_WE
        output_ports:
        - X_WE
    """

    def __init__(self):
        super().__init__()
        self._p = self.DeclareVectorInputPort("p_WE", 3)
        self._X = self.DeclareAbstractOutputPort(
            "X_WE", lambda: AbstractValue.Make(RigidTransform()), self._calc,
            prerequisites_of_calc={self.all_input_ports_ticket()})

    def get_input_port_p_WE(self):
        return self._p

    def get_output_port_X_WE(self):
        return self._X

    def _calc(self, context, output):
        output.set_value(RigidTransform(self._p.Eval(context)))
