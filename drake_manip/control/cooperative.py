# Two or more arms holding one object, controlled in the object's operational space (Fig 7.20, Khatib's augmented object).
"""Cooperative manipulation in the object's operational space (Fig 7.20).

Several arms hold one object rigidly.  Instead of coordinating their joints,
the controller works in the coordinates x of the object's frame O (pose,
rotation first as in :mod:`drake_manip.control.operational_task`).  Arm i, its operational
point placed at O (a point of its end-effector body, since the grasp is
rigid), has the task-space dynamics

    Lambda_i x'' + mu_i + p_i = F_i - W_i

with W_i the wrench it applies on the object at O; the object's own are

    Lambda_L x'' + mu_L + p_L = sum_i W_i

(Newton-Euler about O: Lambda_L its spatial inertia about O, mu_L the
gyroscopic and centripetal terms, p_L its weight;
:func:`~drake_manip.control.grasped_object.object_dynamics`).
Summed, the *augmented object* (Khatib 1988)

    Lambda_+ x'' + mu_+ + p_+ = sum_i F_i,    Lambda_+ = Lambda_L + sum_i Lambda_i,
                                               mu_+ = mu_L + sum_i mu_i,  p_+ = p_L + sum_i p_i

is one operational-space system, so the chapter's law carries over
(7.83-7.85): F_+ = Lambda_+ F' + mu_+ + p_+ with the unit-mass servo
F' = x''_d - k'_v e' - k'_p e, and the object's pose error obeys
e'' + k'_v e' + k'_p e = 0 per axis.  Any split of F_+ among the arms gives
that motion; :class:`CooperativeController` lets each arm carry its own
dynamics and a share of the object's,

    F_i = Lambda_i F' + mu_i + p_i + W_i,    sum_i W_i = Lambda_L F' + mu_L + p_L,

with W the minimum-norm solution through the grasp matrix (the wrenches at
the grasp points with no component in its null space: no internal, squeezing
force; :func:`~drake_manip.control.grasped_object.distribute_wrench`) or
equal shares at O.  Each arm's torque is
tau_i = J_i^T F_i + N_i^T (M_i a_0,i + h_i), with an optional null-space
posture task a_0 for a redundant arm, as in
:class:`~drake_manip.control.operational_space.OperationalSpaceController`; Lambda_i,
mu_i, p_i, J_i and N_i come from
:func:`~drake_manip.control.operational_space.operational_space_terms`.

The controller is a float system: the closed kinematic chain it drives is
simulated by a discrete plant with a weld constraint (SAP), which Drake does
not convert to AutoDiffXd for linearization.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve
from pydrake.systems.framework import LeafSystem, ValueProducer

from .._checks import ArgumentTypeError, check_array, check_nonnegative, check_positive, check_size
from ._elementwise import clamp
from ..robots.control_model import actuation_pseudoinverse, check_control_model
from .grasped_object import (DISTRIBUTIONS, GraspedObject, _distribute_wrench, _object_dynamics,
                             distribute_wrench, grasp_matrix, object_dynamics)
from .operational_task import POSE_SIZE, OperationalTask, TaskFrame, pose_error, pose_vector
from .servo import servo_gains
from .task_dynamics import DEFAULT_SINGULARITY_THRESHOLD, effort_limits, operational_space_terms

__all__ = [
    "AugmentedObjectTerms",
    "CooperatingArm",
    "CooperativeController",
    "DISTRIBUTIONS",
    "GraspedObject",
    "augmented_object_terms",
    "distribute_wrench",
    "grasp_matrix",
    "grasping_positions",
    "object_dynamics",
]

def _as_transform(name, X):
    if isinstance(X, RigidTransform):
        return X
    X = check_array(name, X)
    if X.shape == (3,):
        return RigidTransform(X)
    if X.shape == (4, 4):
        R = X[:3, :3]
        if not (np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0.0
                and np.array_equal(X[3], [0.0, 0.0, 0.0, 1.0])):
            raise ValueError(f"{name} as a 4 x 4 matrix must be a rigid transform (a rotation, a "
                             f"translation and the last row 0 0 0 1), got {X!r}")
        return RigidTransform(X)
    raise ValueError(f"{name} must be a RigidTransform, a 4 x 4 matrix or a translation, got {X!r}")


@dataclass(frozen=True)
class CooperatingArm:
    """One arm of a cooperative task: its control model and its grasp.

    Args:
        name: Names the arm's ports (``estimated_state_<name>``, ``actuation_<name>``).
        control_model: A finalized MultibodyPlant of this arm alone, placed
            where it stands in the world (its world frame is the scene's).
        X_EO: The object frame O in the arm's end-effector frame E (the rigid
            grasp), a RigidTransform.
        frame: The end-effector frame's name in ``control_model``.
        posture: q_0 of the arm's null-space posture task (default: the
            model's default positions); used when the controller's
            ``posture_omega`` is set and the arm is redundant.
    """

    name: str
    control_model: object
    X_EO: RigidTransform
    frame: str = "end_effector"
    posture: tuple | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ValueError(f"name must be an identifier (it names ports), got {self.name!r}")
        check_control_model(self.control_model)
        object.__setattr__(self, "X_EO", _as_transform("X_EO", self.X_EO))
        self.task.find_frame(self.control_model, name=f"arm {self.name!r} task")
        nq = self.control_model.num_positions()
        if self.posture is not None:
            q0 = np.asarray(self.posture, dtype=float)
            if q0.shape != (nq,) or not np.all(np.isfinite(q0)):
                raise ValueError(f"posture of arm {self.name!r} must be {nq} finite joint positions")
            object.__setattr__(self, "posture", tuple(float(v) for v in q0))

    @property
    def task(self) -> OperationalTask:
        """The pose task of O as a point of the end-effector body."""
        return OperationalTask.pose(frame=self.frame, point=tuple(self.X_EO.translation()))


def grasping_positions(arm, X_WO, q_guess=None, *, tolerance=1e-12, iterations=50) -> np.ndarray:
    """Joint positions of ``arm`` holding the object at pose ``X_WO``.

    Drake's ``InverseKinematics`` finds a configuration near ``q_guess``
    (within the joint limits), then Newton steps on the pose error with the
    least-squares inverse of the 6 x n Jacobian refine it to ``tolerance``,
    so that a closed grasp starts exactly closed.

    Args:
        arm: The :class:`CooperatingArm`.
        X_WO: The object's pose (RigidTransform).
        q_guess: Start of the search (default: the model's default positions).
        tolerance: On the pose error's norm (rad, m).
        iterations: Newton steps at most.

    Returns:
        q.

    Raises:
        RuntimeError: No configuration reaches the pose.
        ValueError: A bad ``X_WO``, ``q_guess``, ``tolerance`` or ``iterations``
            (ArgumentTypeError, also a TypeError, for an ``arm`` that is not a CooperatingArm).
    """
    if not isinstance(arm, CooperatingArm):
        raise ArgumentTypeError(f"arm must be a CooperatingArm, got {type(arm).__name__}")
    tolerance = check_positive("tolerance", tolerance, unit="rad, m", owner="grasping_positions")
    iterations = check_size("iterations", iterations, owner="grasping_positions")
    model = arm.control_model
    frame = model.GetFrameByName(arm.frame)
    X_WE = _as_transform("X_WO", X_WO) @ arm.X_EO.inverse()
    if q_guess is None:
        q0 = model.GetPositions(model.CreateDefaultContext())
    else:
        q0 = check_array("q_guess", q_guess, unit="rad")
        if q0.shape != (model.num_positions(),):
            raise ValueError(f"q_guess must have {model.num_positions()} entries (the arm's positions), "
                             f"got shape {q0.shape}")
    ik = InverseKinematics(model)
    ik.AddPositionConstraint(frame, np.zeros(3), model.world_frame(), X_WE.translation() - 1e-4,
                             X_WE.translation() + 1e-4)
    ik.AddOrientationConstraint(frame, RotationMatrix(), model.world_frame(), X_WE.rotation(), 1e-4)
    ik.prog().AddQuadraticErrorCost(np.eye(len(q0)), q0, ik.q())
    ik.prog().SetInitialGuess(ik.q(), q0)
    result = Solve(ik.prog())
    if not result.is_success():
        raise RuntimeError(f"arm {arm.name!r} cannot reach the grasp at the object pose")
    q = result.GetSolution(ik.q())
    task = OperationalTask.pose(frame=arm.frame)
    context = model.CreateDefaultContext()
    x_d = pose_vector(X_WE)
    kinematics = TaskFrame(model, task)
    for _ in range(iterations):
        model.SetPositions(context, q)
        X, J, _ = kinematics.kinematics(context)
        e = pose_error(pose_vector(X), x_d)
        if np.linalg.norm(e) < tolerance:
            return q
        q = q - np.linalg.lstsq(J, e, rcond=None)[0]
    raise RuntimeError(f"arm {arm.name!r}: the grasp pose error stays at {np.linalg.norm(e):.3g}")


@dataclass(frozen=True)
class AugmentedObjectTerms:
    """The augmented object's dynamics at one state (module docstring).

    Attributes:
        Lambda, mu, p: Lambda_+, mu_+, p_+ (6 x 6, 6, 6) at O, world frame.
        object_terms: (Lambda_L, mu_L, p_L).
        arm_terms: Each arm's :class:`~drake_manip.control.operational_space.OperationalSpaceTerms` at O.
        X_WO: The object's pose (through the first arm's kinematics).
        V_WO: Its spatial velocity [w; v_O].
        grasp_points: Each arm's end-effector origin, world frame.
    """

    Lambda: np.ndarray
    mu: np.ndarray
    p: np.ndarray
    object_terms: tuple
    arm_terms: tuple
    X_WO: RigidTransform
    V_WO: np.ndarray
    grasp_points: np.ndarray


def augmented_object_terms(arms, contexts, obj, *,
                           singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD) -> AugmentedObjectTerms:
    """Lambda_+, mu_+, p_+ of the arms and the object they hold, at the arms' states.

    Args:
        arms: The :class:`CooperatingArm` list.
        contexts: One Context of each arm's control model, with q and v set.
        obj: The :class:`GraspedObject`.
        singularity_threshold: r_0 of each arm's Lambda regularization.

    Returns:
        An :class:`AugmentedObjectTerms`.
    """
    terms = []
    for arm, context in zip(arms, contexts):
        terms.append(operational_space_terms(arm.control_model, context, arm.task,
                                             singularity_threshold=singularity_threshold))
    first = arms[0]
    frame0 = first.control_model.GetFrameByName(first.frame)
    X_WO = frame0.CalcPoseInWorld(contexts[0]) @ first.X_EO
    V_WO = terms[0].J @ first.control_model.GetVelocities(contexts[0])
    gravity = first.control_model.gravity_field().gravity_vector()
    Lambda_L, mu_L, p_L = _object_dynamics(obj, X_WO.rotation().matrix(), V_WO[:3], gravity)
    points = np.array([arm.control_model.GetFrameByName(arm.frame).CalcPoseInWorld(c).translation()
                       for arm, c in zip(arms, contexts)])
    return AugmentedObjectTerms(
        Lambda=Lambda_L + sum(t.Lambda for t in terms), mu=mu_L + sum(t.mu for t in terms),
        p=p_L + sum(t.p for t in terms), object_terms=(Lambda_L, mu_L, p_L),
        arm_terms=tuple(terms), X_WO=X_WO, V_WO=V_WO, grasp_points=points)


class CooperativeController(LeafSystem):
    """Operational space control of an object held by several arms (Fig 7.20).

        F' = A_d - k'_v (V_WO - V_d) - k'_p e,   e = [e_o; p_WO - p_d]      (7.85)
        W = shares of Lambda_L F' + mu_L + p_L                               (grasp matrix)
        F_i = Lambda_i F' + mu_i + p_i + W_i,   tau_i = J_i^T F_i + N_i^T (M_i a_0,i + h_i)

    so that sum_i F_i = Lambda_+ F' + mu_+ + p_+ (7.83 for the augmented
    object) and, with exact models, e'' + k'_v e' + k'_p e = 0 per axis.
    The object's pose and velocity are measured through the first arm's
    kinematics and grasp.  Torques are saturated at each arm's effort limits.

    .. pydrake_system::

        name: CooperativeController
        input_ports:
        - estimated_state_<arm> (one per arm)
        - X_WO_desired
        - V_WO_desired (optional, zero)
        - A_WO_desired (optional, zero)
        output_ports:
        - generalized_force_<arm> (one per arm)
        - actuation_<arm> (one per arm)
        - X_WO
        - object_error
        - object_wrench_shares

    ``object_error`` is [e; e'] (12); ``object_wrench_shares`` the W_i, 6 per
    arm in the order of ``arms``.

    Args:
        arms: The :class:`CooperatingArm` list (at least one; names distinct).
        obj: The :class:`GraspedObject`.
        omega: Closed-loop frequency of the object's axes [rad/s], scalar or 6 (7.27).
        zeta: Damping ratio (default 1, 7.28).
        kp, kv: Unit-mass gains instead of omega (6 each or scalars).
        distribution: ``"min_norm"`` (default) or ``"equal"`` (:func:`distribute_wrench`).
        posture_omega: Frequency of each redundant arm's null-space posture
            task [rad/s] (default 5; None turns it off).
        posture_zeta: Its damping ratio (default 1).
        singularity_threshold: r_0 of the arms' Lambda regularization.
        torque_limits: ``"model"`` (each arm's actuator effort limits) or None.

    Raises:
        ValueError: Bad arms, object, gains or options (the message names them).

    Example::

        controller = builder.AddSystem(CooperativeController(
            [CooperatingArm("left", left_model, X_EO_left), CooperatingArm("right", right_model, X_EO_right)],
            GraspedObject.box(2.0, (0.3, 0.1, 0.1)), omega=10.0))
    """

    def __init__(self, arms, obj, *, omega=None, zeta=1.0, kp=None, kv=None,
                 distribution="min_norm", posture_omega=5.0, posture_zeta=1.0,
                 singularity_threshold=DEFAULT_SINGULARITY_THRESHOLD, torque_limits="model"):
        super().__init__()
        if isinstance(arms, CooperatingArm) or not hasattr(arms, "__iter__") or isinstance(arms, str):
            raise ArgumentTypeError(f"arms must be a non-empty sequence of CooperatingArm, got {arms!r}")
        arms = tuple(arms)
        if not arms or not all(isinstance(a, CooperatingArm) for a in arms):
            raise ValueError("arms must be a non-empty sequence of CooperatingArm")
        names = [a.name for a in arms]
        if len(set(names)) != len(names):
            raise ValueError(f"arms must have distinct names, got {names}")
        if not isinstance(obj, GraspedObject):
            raise ValueError(f"obj must be a GraspedObject, got {type(obj).__name__}")
        if distribution not in DISTRIBUTIONS:
            raise ValueError(f"distribution must be one of {DISTRIBUTIONS}, got {distribution!r}")
        if torque_limits not in ("model", None):
            raise ValueError(f"torque_limits must be 'model' or None, got {torque_limits!r}")
        check_positive("singularity_threshold", singularity_threshold)
        self._arms, self._obj = arms, obj
        self._kp, self._kv, _ = servo_gains(6, omega=omega, zeta=zeta, kp=kp, kv=kv)
        self._distribution = distribution
        self._threshold = singularity_threshold
        if posture_omega is not None:
            self._kp0, self._kv0, _ = servo_gains(
                1, omega=check_positive("posture_omega", posture_omega, unit="rad/s"),
                zeta=check_nonnegative("posture_zeta", posture_zeta))
        else:
            self._kp0 = self._kv0 = None
        self._state_ports, self._caches, self._arm_data = [], [], []
        for arm in arms:
            model = arm.control_model
            nq, nv = model.num_positions(), model.num_velocities()
            port = self.DeclareVectorInputPort(f"estimated_state_{arm.name}", nq + nv)
            self._state_ports.append(port)
            self._caches.append(self._declare_model_context(model, port))
            posture = (np.asarray(arm.posture) if arm.posture is not None
                       else model.GetPositions(model.CreateDefaultContext()))
            redundant = self._kp0 is not None and nv > 6 and nq == nv
            self._arm_data.append(dict(
                nv=nv, posture=posture, redundant=redundant,
                limits=effort_limits(model) if torque_limits == "model" else None,
                Binv=actuation_pseudoinverse(model), frame=model.GetFrameByName(arm.frame)))
        self._pose_d = self.DeclareVectorInputPort("X_WO_desired", POSE_SIZE)
        self._velocity_d = self.DeclareVectorInputPort("V_WO_desired", 6)
        self._acceleration_d = self.DeclareVectorInputPort("A_WO_desired", 6)
        self._commands = self.DeclareCacheEntry(
            "cooperative_commands", ValueProducer(allocate=AbstractValue.Make(dict()).Clone,
                                             calc=self._calc_commands),
            prerequisites_of_calc={self.all_input_ports_ticket()})
        tickets = {self._commands.ticket()}
        self._tau_ports, self._u_ports = {}, {}
        for i, arm in enumerate(arms):
            nv = self._arm_data[i]["nv"]
            self._tau_ports[arm.name] = self.DeclareVectorOutputPort(
                f"generalized_force_{arm.name}", nv, self._make_copy(i, "tau"),
                prerequisites_of_calc=tickets)
            self._u_ports[arm.name] = self.DeclareVectorOutputPort(
                f"actuation_{arm.name}", self._arm_data[i]["Binv"].shape[0], self._make_copy(i, "u"),
                prerequisites_of_calc=tickets)
        self._pose_port = self.DeclareVectorOutputPort(
            "X_WO", POSE_SIZE, lambda c, o: o.SetFromVector(self._commands.Eval(c)["X_WO"]),
            prerequisites_of_calc=tickets)
        self._error_port = self.DeclareVectorOutputPort(
            "object_error", 12, lambda c, o: o.SetFromVector(self._commands.Eval(c)["error"]),
            prerequisites_of_calc=tickets)
        self._shares_port = self.DeclareVectorOutputPort(
            "object_wrench_shares", 6 * len(arms),
            lambda c, o: o.SetFromVector(self._commands.Eval(c)["shares"].ravel()),
            prerequisites_of_calc=tickets)

    # Ports.
    def get_input_port_estimated_state(self, arm):
        """The ``estimated_state_<arm>`` input ([q; v] of that arm)."""
        return self._state_ports[self._index(arm)]

    def get_input_port_X_WO_desired(self):
        return self._pose_d

    def get_input_port_V_WO_desired(self):
        return self._velocity_d

    def get_input_port_A_WO_desired(self):
        return self._acceleration_d

    def get_output_port_generalized_force(self, arm):
        return self._tau_ports[self._arms[self._index(arm)].name]

    def get_output_port_actuation(self, arm):
        return self._u_ports[self._arms[self._index(arm)].name]

    def get_output_port_X_WO(self):
        return self._pose_port

    def get_output_port_object_error(self):
        return self._error_port

    def get_output_port_object_wrench_shares(self):
        """W_i, the wrench each arm is to apply on the object at O (world), 6 per arm."""
        return self._shares_port

    @property
    def arms(self):
        return self._arms

    @property
    def grasped_object(self):
        return self._obj

    @property
    def gains(self):
        """The unit-mass gains (k'_p, k'_v) of the object's six axes."""
        return self._kp.copy(), self._kv.copy()

    def _index(self, arm):
        names = [a.name for a in self._arms]
        if isinstance(arm, str) and arm in names:
            return names.index(arm)
        if isinstance(arm, (int, np.integer)) and 0 <= arm < len(names):
            return int(arm)
        raise ValueError(f"arm must be one of {names} or an index, got {arm!r}")

    def _declare_model_context(self, model, port):
        def calc(context, value, model=model, port=port):
            model.SetPositionsAndVelocities(value.get_mutable_value(), port.Eval(context))

        return self.DeclareCacheEntry(
            f"control_model_context_{port.get_name()}",
            ValueProducer(allocate=AbstractValue.Make(model.CreateDefaultContext()).Clone, calc=calc),
            prerequisites_of_calc={self.input_port_ticket(port.get_index())})

    def _make_copy(self, i, key):
        def copy(context, output):
            output.SetFromVector(self._commands.Eval(context)[key][i])

        return copy

    def _calc_commands(self, context, value):
        contexts = [cache.Eval(context) for cache in self._caches]
        terms = augmented_object_terms(self._arms, contexts, self._obj,
                                       singularity_threshold=self._threshold)
        x = pose_vector(terms.X_WO)
        e = pose_error(x, self._pose_d.Eval(context))
        edot = terms.V_WO.copy()
        if self._velocity_d.HasValue(context):
            edot = edot - self._velocity_d.Eval(context)
        f = -self._kv * edot - self._kp * e
        if self._acceleration_d.HasValue(context):
            f = f + self._acceleration_d.Eval(context)
        Lambda_L, mu_L, p_L = terms.object_terms
        shares = _distribute_wrench(Lambda_L @ f + mu_L + p_L, terms.X_WO.translation(),
                                    terms.grasp_points, self._distribution)
        taus, us = [], []
        for arm, data, arm_terms, c, W in zip(self._arms, self._arm_data, terms.arm_terms,
                                              contexts, shares):
            F = arm_terms.Lambda @ f + arm_terms.mu + arm_terms.p + W
            tau0 = arm_terms.h
            if data["redundant"]:
                model = arm.control_model
                q, v = model.GetPositions(c), model.GetVelocities(c)
                a0 = -self._kp0[0] * (q - data["posture"]) - self._kv0[0] * v
                tau0 = tau0 + arm_terms.M @ a0
            tau = arm_terms.J.T @ F + arm_terms.N.T @ tau0
            if data["limits"] is not None:
                tau = clamp(tau, data["limits"])
            taus.append(tau)
            us.append(data["Binv"] @ tau)
        value.set_value(dict(tau=taus, u=us, X_WO=x, error=np.concatenate([e, edot]),
                             shares=shares, F_prime=f))

    def law(self, context) -> dict:
        """The law's quantities at ``context``: tau, u per arm, X_WO, error, shares (W_i), F_prime."""
        return self._commands.Eval(context)

