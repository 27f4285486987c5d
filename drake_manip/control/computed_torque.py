# The computed-torque controller of Fig 7.19: unit-mass servo (7.67) + joint-space decoupling (7.64).
"""Joint-space dynamic control, the computed-torque controller of Fig 7.19.

.. math::

    \\tau' = \\ddot q_d - k'_v (\\dot q - \\dot q_d) - k'_p (q - q_d)
             [- k'_i \\textstyle\\int (q - q_d)\\,dt]        \\qquad (7.67)

    \\tau = \\hat M(q)\\, \\tau' + \\hat v(q, \\dot q) + \\hat g(q)   \\qquad (7.64)

With perfect estimates every joint's error obeys its own
e'' + k'_v e' + k'_p e = 0 (7.68), decoupled from the others.
:class:`ComputedTorqueController` is a small Diagram of the two parts, the
servo (7.67) and the decoupling (7.64), with an optional ``Saturation`` at
the actuators' effort limits; it exports the ports of Drake's
``InverseDynamicsController``, so either can take the other's place.  The
decoupling is Drake's C++ ``InverseDynamics`` of the control model (the
blocks of :class:`~drake_manip.control.decoupling.JointSpaceDecoupling`); the servo
is Drake's ``Multiplexer`` and ``MatrixGain`` when k'_i = 0 (the blocks of
:class:`~drake_manip.control.servo.LinearUnitMassServo`) and a
:class:`~drake_manip.control.servo.UnitMassServo` (the LeafSystem with the PID
integral and anti-windup) otherwise.

On a discrete plant of step h (Drake's default SAP-family solvers) the step
applies joint damping implicitly, (M + h D) a = tau - v(q, q') - g(q) - D q', so (7.64)
needs M^ + h D^: build the control model with
``make_control_model(..., time_step=h)`` or pass it to
:func:`~drake_manip.robots.control_model.match_discrete_plant` before the
controller is built.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Saturation

from .._checks import as_gain_vector, check_sampling_period
from ..robots.control_model import check_control_model
from .decoupling import _add_decoupling
from .servo import UnitMassServo, _add_linear_servo, _ServoInputs, servo_gains

__all__ = ["ComputedTorqueController", "actuator_effort_limits", "integral_authority_limit"]


def actuator_effort_limits(plant) -> np.ndarray:
    """The effort limits of ``plant``'s actuators, in actuator order [N m or N].

    Args:
        plant: A finalized MultibodyPlant.

    Raises:
        ValueError: The plant has no actuators, or an actuator has no finite
            positive limit.
    """
    if plant.num_actuators() == 0:
        raise ValueError("the control model has no actuators, hence no effort limits")
    limits = np.array([plant.get_joint_actuator(i).effort_limit()
                       for i in plant.GetJointActuatorIndices()], dtype=float)
    if not np.all(np.isfinite(limits) & (limits > 0)):
        raise ValueError(
            f"effort_limits='model' needs finite positive actuator effort limits, got {limits.tolist()}")
    return limits


def integral_authority_limit(control_model, effort_limits, ki, *, positions=None) -> np.ndarray:
    """Anti-windup bound on the servo's integral: the integral term may ask for
    at most the torque the actuators can give.

    The PID term of (7.67) adds -k'_i z to tau', hence about -M^_ii k'_i z_i
    to joint i's torque; bounding |z_i| by

        z_max,i = tau_max,i / (k'_i M^_ii(q_0)),  tau_max = |B| u_max,

    keeps that contribution within the actuator's range, so the integral
    cannot wind up while the actuators saturate.

    Args:
        control_model: The controller's MultibodyPlant.
        effort_limits: u_max per actuator.
        ki: Unit-mass integral gains k'_i per joint (zero entries get no bound,
            returned as +inf).
        positions: q_0 at which M^ is evaluated (default: the model's default
            positions).

    Returns:
        z_max per joint [rad s or m s].
    """
    nv = control_model.num_velocities()
    ki = as_gain_vector("ki", ki, nv)
    context = control_model.CreateDefaultContext()
    if positions is not None:
        control_model.SetPositions(context, np.asarray(positions, dtype=float))
    M = control_model.CalcMassMatrix(context)
    tau_max = np.abs(control_model.MakeActuationMatrix()) @ np.asarray(effort_limits, dtype=float)
    with np.errstate(divide="ignore"):
        z_max = np.where(ki > 0, tau_max / (np.where(ki > 0, ki, 1.0) * np.diag(M)), np.inf)
    return z_max


class ComputedTorqueController(Diagram, _ServoInputs):
    """Computed-torque control (Fig 7.19): servo (7.67) + decoupling (7.64).

        tau' = q''_d - k'_v (q' - q'_d) - k'_p (q - q_d) [- k'_i int (q - q_d) dt]   (7.67)
        tau  = M^(q) tau' + v^(q, q') + g^(q)                                          (7.64)

    With perfect estimates each joint's error obeys e'' + k'_v e' + k'_p e = 0
    (7.68).  Same ports and torque as Drake's ``InverseDynamicsController``
    with kp = k'_p, kd = k'_v, ki = k'_i (whose integral is int (q_d - q) dt).

    .. pydrake_system::

        name: ComputedTorqueController
        input_ports:
        - estimated_state
        - desired_state
        - desired_acceleration (optional, zero when unconnected)
        output_ports:
        - generalized_force
        - actuation

    Assumes nq = nv for the control model; ``actuation`` and effort limits
    need it fully actuated.  :attr:`servo` and :attr:`decoupling` are the
    blocks of (7.67) and (7.64).

    Args:
        control_model: Finalized MultibodyPlant of the estimates M^, v^, g^.
        omega: Closed-loop frequency [rad/s] per joint (7.27, 7.28).
        zeta: Damping ratio per joint (default 1).
        kp, kv: k'_p [1/s^2] and k'_v [1/s] instead of omega.
        ki: k'_i [1/s^3] of the PID law (7.43); default zero.
        effort_limits: None, ``"model"`` (the model's actuator limits) or
            u_max per actuator: ``actuation`` is clipped to [-u_max, u_max].
        integral_limit: Anti-windup bound on |int e dt| per joint (default:
            :func:`integral_authority_limit` with effort limits and
            ``anti_windup``, else none).
        anti_windup: Derive that default bound (default True).
        sampling_period: None for a continuous law, else the period [s] at
            which tau is computed and held (the servo stays continuous).

    Example::

        controller = builder.AddSystem(ComputedTorqueController(control_model, omega=10.0))
        builder.Connect(plant.get_state_output_port(), controller.get_input_port_estimated_state())
        builder.Connect(reference.get_output_port(), controller.get_input_port_desired_state())
        builder.Connect(controller.get_output_port_actuation(), plant.get_actuation_input_port())
    """

    def __init__(self, control_model, *, omega=None, zeta=1.0, kp=None, kv=None, ki=None,
                 effort_limits=None, integral_limit=None, anti_windup=True,
                 sampling_period=None):
        super().__init__()
        check_control_model(control_model)
        nq, nv = control_model.num_positions(), control_model.num_velocities()
        if nq != nv:
            raise ValueError(
                "control_model must have num_positions() == num_velocities() for a joint "
                f"servo, got {nq} and {nv}")
        self._control_model = control_model
        self._period = check_sampling_period(sampling_period)
        builder = DiagramBuilder()
        blocks = _add_decoupling(builder, float, control_model, self._period)
        self._decoupling = blocks.inverse_dynamics
        fully_actuated = blocks.actuation is not None
        if effort_limits is None:
            self._effort_limits = None
        else:
            if not fully_actuated:
                raise ValueError(
                    "effort_limits need a fully actuated control_model (limits act on the "
                    f"actuation u); it has {control_model.num_actuators()} actuators for "
                    f"{nv} velocities")
            if isinstance(effort_limits, str):
                if effort_limits != "model":
                    raise ValueError(
                        f"effort_limits must be None, 'model' or one limit per actuator, got {effort_limits!r}")
                limits = actuator_effort_limits(control_model)
            else:
                limits = as_gain_vector("effort_limits", effort_limits,
                                        control_model.num_actuators(), positive=True)
            self._effort_limits = limits
        self._gains = servo_gains(nv, omega=omega, zeta=zeta, kp=kp, kv=kv, ki=ki)
        has_integral = bool(np.any(self._gains[2] > 0))
        if (integral_limit is None and anti_windup and self._effort_limits is not None
                and has_integral):
            bound = integral_authority_limit(control_model, self._effort_limits, self._gains[2])
            # Joints without an integral keep a finite (unused) bound for the servo.
            integral_limit = np.where(np.isfinite(bound), bound, 1.0)
        self._integral_limit = (None if integral_limit is None
                                else as_gain_vector("integral_limit", integral_limit, nv, positive=True))

        if has_integral:
            self._servo = builder.AddNamedSystem("servo tau' (7.67)", UnitMassServo(
                nv, kp=self._gains[0], kv=self._gains[1], ki=self._gains[2],
                integral_limit=self._integral_limit))
            servo_inputs = (self._servo.get_input_port_estimated_state(),
                            self._servo.get_input_port_desired_state(),
                            self._servo.get_input_port_desired_acceleration())
            command = self._servo.get_output_port_commanded_acceleration()
        else:
            linear = _add_linear_servo(builder, float, self._gains[0], self._gains[1],
                                       law="tau' = q''_d - k'_v e' - k'_p e (7.67)")
            servo_inputs = (linear.estimated_state, linear.desired_state,
                            linear.desired_acceleration)
            command = linear.commanded_acceleration
            self._servo = command.get_system()
        builder.Connect(command, blocks.commanded_acceleration)
        builder.ExportInput(servo_inputs[0], "estimated_state")
        builder.ConnectInput("estimated_state", blocks.estimated_state)
        builder.ExportInput(servo_inputs[1], "desired_state")
        builder.ExportInput(servo_inputs[2], "desired_acceleration")

        self._saturation = None
        if self._effort_limits is None:
            builder.ExportOutput(blocks.generalized_force, "generalized_force")
            if fully_actuated:
                builder.ExportOutput(blocks.actuation, "actuation")
        else:
            self._saturation = builder.AddNamedSystem(
                "effort limits", Saturation(-self._effort_limits, self._effort_limits))
            builder.Connect(blocks.actuation, self._saturation.get_input_port())
            B = control_model.MakeActuationMatrix()
            if B.shape == (nv, nv) and np.array_equal(B, np.eye(nv)):
                builder.ExportOutput(self._saturation.get_output_port(), "generalized_force")
            else:
                to_tau = builder.AddNamedSystem("B u", MatrixGain(B))
                builder.Connect(self._saturation.get_output_port(), to_tau.get_input_port())
                builder.ExportOutput(to_tau.get_output_port(), "generalized_force")
            builder.ExportOutput(self._saturation.get_output_port(), "actuation")
        builder.BuildInto(self)
        self.set_name("computed torque")

    def get_output_port_generalized_force(self):
        return self.GetOutputPort("generalized_force")

    def get_output_port_actuation(self):
        """The actuation u (saturated when effort limits are set).

        Raises:
            RuntimeError: The control model is not fully actuated.
        """
        if not self.HasOutputPort("actuation"):
            raise RuntimeError(
                "this ComputedTorqueController's control model is not fully actuated, "
                "so it has no actuation output (use generalized_force)")
        return self.GetOutputPort("actuation")

    @property
    def servo(self):
        """The block computing tau' (7.67): the :class:`~drake_manip.control.servo.UnitMassServo`
        when k'_i > 0, else Drake's ``MatrixGain`` K of the linear law
        (fed by a ``Multiplexer`` of [x; x_d; q''_d])."""
        return self._servo

    @property
    def decoupling(self):
        """The block computing (7.64): Drake's C++ ``InverseDynamics`` of the control model
        (``get_input_port_desired_acceleration()`` is this controller's tau')."""
        return self._decoupling

    @property
    def saturation(self):
        """The ``Saturation`` at the effort limits, or None."""
        return self._saturation

    @property
    def control_model(self):
        """The MultibodyPlant whose estimates M^, v^, g^ the decoupling uses."""
        return self._control_model

    @property
    def gains(self):
        """The unit-mass gains (k'_p, k'_v, k'_i) as float arrays."""
        return tuple(g.copy() for g in self._gains)

    @property
    def effort_limits(self):
        """u_max per actuator, or None."""
        return None if self._effort_limits is None else self._effort_limits.copy()

    @property
    def integral_limit(self):
        """The anti-windup bound on |int e dt| per joint, or None."""
        return None if self._integral_limit is None else self._integral_limit.copy()

    @property
    def sampling_period(self):
        """The sampling period [s], or None for a continuous law."""
        return self._period

    def servo_context(self, root_context):
        """The servo's Context inside ``root_context`` (e.g. to set its integral when k'_i > 0)."""
        return self._servo.GetMyMutableContextFromRoot(root_context)
