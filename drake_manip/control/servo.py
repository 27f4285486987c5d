# The unit-mass servo: PD, trajectory tracking and PID on a commanded acceleration.
"""The servo portion of the chapter's controllers.

The chapter splits every controller into a *servo* designed for a unit mass
and a *model-based portion* that makes the real system look like one.  This
module holds the servo:

.. math::

    f' = \\ddot x_d - k'_v (\\dot x - \\dot x_d) - k'_p (x - x_d)
         - k'_i \\int (x - x_d)\\,dt

which is the PD goal law of section 7.3.1 (zero desired velocity and
acceleration), the trajectory-tracking law (7.35) and the PID law (7.43).
The gains are either given directly as unit-mass gains or designed from a
closed-loop frequency and damping ratio, k'_p = omega^2 (7.27),
k'_v = 2 zeta omega (7.28).

Two systems compute it:

- :class:`UnitMassServo`, a LeafSystem: every form of the law (PD, tracking,
  PID with anti-windup, continuous or sampled);
- :class:`LinearUnitMassServo`, a Diagram of Drake's C++ primitives for the
  law without an integral, continuous: f' = [-K_p  -K_v  K_p  K_v  I]
  [x; xd; x_d; xd_d; xdd_d] is linear, so a ``Multiplexer`` and a
  ``MatrixGain`` compute it with no Python call per evaluation.  Same ports,
  accessors and outputs as :class:`UnitMassServo` with k'_i = 0.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_template import TemplateClass
from pydrake.systems.framework import DiagramBuilder_, Diagram_, LeafSystem_
from pydrake.systems.primitives import MatrixGain_, Multiplexer_, PassThrough_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_sampling_period, check_size
from ..design import unit_mass_gains
from ._elementwise import clamp
from .law_system import ControlLawSystem

__all__ = ["ANTI_WINDUP", "LinearUnitMassServo", "LinearUnitMassServo_", "UnitMassServo", "UnitMassServo_",
           "servo_gains"]

ANTI_WINDUP = ("clamp", "conditional")
"""Anti-windup schemes of :class:`UnitMassServo`: clamping the integral, or conditional integration."""


def servo_gains(num_dofs, *, omega=None, zeta=1.0, kp=None, kv=None, ki=None):
    """Resolves the servo's unit-mass gains from either form the user gives.

    Either ``omega`` (with ``zeta``) or both ``kp`` and ``kv`` must be given,
    not both.  ``omega`` designs k'_p = omega^2 (7.27), k'_v = 2 zeta omega
    (7.28).  ``ki`` (k'_i of 7.43) defaults to zero.

    Args:
        num_dofs: Number of servoed axes.
        omega: Desired closed-loop natural frequency [rad/s], scalar or per axis.
        zeta: Desired damping ratio, scalar or per axis.
        kp: Unit-mass stiffness k'_p [1/s^2], scalar or per axis.
        kv: Unit-mass damping k'_v [1/s], scalar or per axis.
        ki: Unit-mass integral gain k'_i [1/s^3], scalar or per axis.

    Returns:
        Tuple (kp, kv, ki) of float arrays of length ``num_dofs``.

    Raises:
        ValueError: Both or neither forms given, or a gain of the wrong
            length or sign.
    """
    n = check_size("num_dofs", num_dofs)
    if omega is not None:
        if kp is not None or kv is not None:
            raise ValueError("give either omega (and zeta) or kp and kv, not both")
        w = as_gain_vector("omega", omega, n, positive=True)
        z = as_gain_vector("zeta", zeta, n)
        kp_, kv_ = unit_mass_gains(w, z)
    else:
        if kp is None or kv is None:
            raise ValueError("give either omega (and zeta) or both kp and kv")
        kp_ = as_gain_vector("kp", kp, n)
        kv_ = as_gain_vector("kv", kv, n)
    ki_ = np.zeros(n) if ki is None else as_gain_vector("ki", ki, n)
    return kp_, kv_, ki_


@TemplateSystem.define("UnitMassServo_", T_list=[float, AutoDiffXd])
def UnitMassServo_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Unit-mass servo: PD, trajectory tracking and PID (7.35, 7.43).

        Computes the commanded acceleration of a unit-mass system

            f' = xdd_d - k'_v (xd - xd_d) - k'_p (x - x_d) - k'_i z,
            z = integral of (x - x_d) dt,

        per axis.  Without ``desired_acceleration`` connected the
        feed-forward xdd_d is zero (the goal-position law of 7.3.1); with
        k'_i = 0 no integral state is declared.

        The integral z is Drake state: continuous (dz/dt = e) for a continuous
        law, discrete (z[k+1] = z[k] + h e[k]) when sampled.  Two anti-windup
        schemes bound it:

        - clamping (``anti_windup="clamp"``, the default): with
          ``integral_limit`` the integral is clamped to [-limit, limit] and
          stops integrating while the error pushes it outward;
        - conditional integration (``anti_windup="conditional"``): the
          ``commanded_force`` input reads the force f the actuator is asked
          for (the model-based portion's output, f = alpha f' + beta with
          alpha > 0), and axis i stops integrating while |f_i| >= the
          ``effort_limit`` and the integral's change -k'_i e_i would push f_i
          further out (f_i k'_i e_i < 0); ``integral_limit`` may clamp as well.
          f' does not depend on ``commanded_force``, so the loop through it
          is not algebraic.

        With a ``sampling_period`` the law is a sampled-data controller: at
        initialization and at every sample it reads its inputs and the output
        holds f' until the next sample (a zero-order hold), as a real robot's
        servo does; the integral advances at the periodic samples.

        .. pydrake_system::

            name: UnitMassServo
            input_ports:
            - estimated_state
            - desired_state
            - desired_acceleration (optional)
            - commanded_force (conditional integration only)
            output_ports:
            - commanded_acceleration

        Args:
            num_dofs: Number of axes n; ``estimated_state`` and
                ``desired_state`` are [x; xd] of size 2n.
            omega: Desired closed-loop frequency [rad/s] (7.27, 7.28).
            zeta: Desired damping ratio (default 1, critically damped).
            kp: k'_p, instead of omega.
            kv: k'_v, instead of omega.
            ki: k'_i of the PID law (7.43); default zero (no integral).
            integral_limit: Anti-windup bound on |z| per axis [unit*s].
            anti_windup: ``"clamp"`` (the integral is only bounded by
                ``integral_limit``) or ``"conditional"`` (conditional
                integration on the actuator's saturation; needs ``ki`` and
                ``effort_limit``).
            effort_limit: The actuator's force limit f_max per axis [N or N m],
                for conditional integration.
            sampling_period: None for a continuous law, else the period [s] of a
                sampled law (first sample at initialization, held between samples).

        Example::

            servo = builder.AddSystem(UnitMassServo(1, omega=10.0))       # k'_p = 100, k'_v = 20
            builder.Connect(plant.get_state_output_port(), servo.get_input_port_estimated_state())
            builder.Connect(goal.get_output_port(), servo.get_input_port_desired_state())
            # f' drives a model-based portion, e.g. MassFrictionCompensation

            # PID with conditional integration on an actuator limited to 20 N:
            pid = builder.AddSystem(UnitMassServo(1, kp=192.0, kv=24.0, ki=512.0,
                                                  anti_windup="conditional", effort_limit=20.0))
            builder.Connect(compensation.get_output_port_generalized_force(),
                            pid.get_input_port_commanded_force())
        """

        def _construct(self, num_dofs, *, omega=None, zeta=1.0, kp=None, kv=None,
                       ki=None, integral_limit=None, anti_windup="clamp", effort_limit=None,
                       sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            n = check_size("num_dofs", num_dofs)
            self._n = n
            self._kp, self._kv, self._ki = servo_gains(
                n, omega=omega, zeta=zeta, kp=kp, kv=kv, ki=ki)
            self._integral_limit = (
                None if integral_limit is None
                else as_gain_vector("integral_limit", integral_limit, n, positive=True))
            self._period = check_sampling_period(sampling_period)
            self._has_integral = bool(np.any(self._ki != 0.0))
            if anti_windup not in ANTI_WINDUP:
                raise ValueError(f"anti_windup must be one of {ANTI_WINDUP}, got {anti_windup!r}")
            self._conditional = anti_windup == "conditional"
            if self._conditional:
                if not self._has_integral:
                    raise ValueError("anti_windup='conditional' needs an integral gain ki")
                if effort_limit is None:
                    raise ValueError("anti_windup='conditional' needs effort_limit")
                self._effort_limit = as_gain_vector("effort_limit", effort_limit, n, positive=True)
            elif effort_limit is not None:
                raise ValueError("effort_limit is for anti_windup='conditional'")
            else:
                self._effort_limit = None
            self._args = dict(num_dofs=n, kp=self._kp, kv=self._kv, ki=self._ki,
                              integral_limit=self._integral_limit, anti_windup=anti_windup,
                              effort_limit=self._effort_limit, sampling_period=self._period)

            self._estimated_state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._desired_state = self.DeclareVectorInputPort("desired_state", 2 * n)
            self._desired_acceleration = self.DeclareVectorInputPort(
                "desired_acceleration", n)
            law_inputs = [self._estimated_state, self._desired_state, self._desired_acceleration]
            self._commanded_force = (self.DeclareVectorInputPort("commanded_force", n)
                                     if self._conditional else None)

            if self._period is None:
                inputs = {self.input_port_ticket(p.get_index()) for p in law_inputs}
                if self._has_integral:
                    self.DeclareContinuousState(n)
                    inputs.add(self.xc_ticket())
                self._declare_law_output("commanded_acceleration", n, prerequisites=inputs)
            else:
                self._declare_law_output("commanded_acceleration", n, self._period,
                                         on_sample=self._integrate if self._has_integral else None)
                if self._has_integral:
                    self._integral = self.DeclareDiscreteState(n)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, converter=converter, **other._args)

        # Accessors, named as Drake's controllers name theirs.
        def get_input_port_estimated_state(self):
            return self._estimated_state

        def get_input_port_desired_state(self):
            return self._desired_state

        def get_input_port_desired_acceleration(self):
            return self._desired_acceleration

        def get_input_port_commanded_force(self):
            """The actuator's commanded force f (conditional integration only)."""
            if self._commanded_force is None:
                raise RuntimeError("this servo has no commanded_force input: it is built "
                                   "with anti_windup='conditional'")
            return self._commanded_force

        def get_output_port_commanded_acceleration(self):
            return self._law_port

        @property
        def anti_windup(self):
            """``"clamp"`` or ``"conditional"``."""
            return "conditional" if self._conditional else "clamp"

        @property
        def effort_limit(self):
            """f_max per axis of conditional integration (None when clamping)."""
            return None if self._effort_limit is None else self._effort_limit.copy()

        @property
        def gains(self):
            """The unit-mass gains (k'_p, k'_v, k'_i) as float arrays."""
            return self._kp.copy(), self._kv.copy(), self._ki.copy()

        @property
        def sampling_period(self):
            """The sampling period [s], or None for a continuous law."""
            return self._period

        def _errors(self, context):
            n = self._n
            x = self._estimated_state.Eval(context)
            xd = self._desired_state.Eval(context)
            e = x[:n] - xd[:n]
            edot = x[n:] - xd[n:]
            return e, edot

        def _feedforward(self, context):
            if self._desired_acceleration.HasValue(context):
                return self._desired_acceleration.Eval(context)
            return np.zeros(self._n)

        def _law(self, context):
            e, edot = self._errors(context)
            f = self._feedforward(context) - self._kv * edot - self._kp * e
            if self._has_integral:
                f = f - self._ki * self._held_integral(context)
            return f

        def _held_integral(self, context):
            """The integral of the error (continuous or discrete state), clamped at its limit."""
            integral = (context.get_continuous_state_vector().CopyToVector()
                        if self._period is None
                        else context.get_discrete_state(self._integral).CopyToVector())
            if self._integral_limit is not None:
                integral = clamp(integral, self._integral_limit)
            return integral

        def _integral_rate(self, context, integral, e):
            rate = np.array(e, copy=True)
            if self._integral_limit is not None:
                for i in range(self._n):
                    lim = self._integral_limit[i]
                    if (integral[i] >= lim and e[i] > 0) or (integral[i] <= -lim and e[i] < 0):
                        rate[i] = e[i] * 0.0
            if self._conditional:
                force = self._commanded_force.Eval(context)
                for i in range(self._n):
                    if abs(force[i]) >= self._effort_limit[i] and force[i] * self._ki[i] * e[i] < 0:
                        rate[i] = e[i] * 0.0
            return rate

        def DoCalcTimeDerivatives(self, context, derivatives):
            # Only the continuous PID law has continuous state (the integral);
            # Diagrams call this on every subsystem, stateful or not.
            if self._period is not None or not self._has_integral:
                return
            integral = context.get_continuous_state_vector().CopyToVector()
            e, _ = self._errors(context)
            derivatives.get_mutable_vector().SetFromVector(
                self._integral_rate(context, integral, e))

        def _integrate(self, context, discrete_state):
            """z[k+1] = z[k] + h e[k], clamped to the limit, at every sample."""
            integral = context.get_discrete_state(self._integral).CopyToVector()
            e, _ = self._errors(context)
            new = integral + self._period * self._integral_rate(context, integral, e)
            if self._integral_limit is not None:
                new = clamp(new, self._integral_limit)
            discrete_state.get_mutable_vector(self._integral).SetFromVector(new)

    return Impl


UnitMassServo = UnitMassServo_[None]


class _LinearServoBlocks(NamedTuple):
    """The ports of the linear servo's blocks in a DiagramBuilder (see :func:`_add_linear_servo`)."""

    estimated_state: object
    desired_state: object
    desired_acceleration: object
    commanded_acceleration: object


def _linear_servo_matrix(kp, kv):
    """K of f' = K [x; xd; x_d; xd_d; xdd_d] = xdd_d - k'_v (xd - xd_d) - k'_p (x - x_d)."""
    kp, kv = np.diag(kp), np.diag(kv)
    return np.hstack([-kp, -kv, kp, kv, np.eye(len(kp))])


def _add_linear_servo(builder, T, kp, kv, law="f' = xdd_d - k'_v e' - k'_p e (7.35)"):
    """Adds PassThrough (xdd_d, zero when unconnected) -> Multiplexer -> MatrixGain K to ``builder``.

    One implementation for :class:`LinearUnitMassServo` and for controllers
    that lay its blocks out in their own Diagram.

    Args:
        builder: A DiagramBuilder_[T].
        T: The scalar type.
        kp, kv: The unit-mass gains per axis.
        law: The law as the MatrixGain's name shows it.

    Returns:
        The :class:`_LinearServoBlocks` ports, not yet connected or exported.
    """
    n = len(kp)
    feedforward = builder.AddNamedSystem("servo xdd_d (zero when unconnected)", PassThrough_[T](n))
    inputs = builder.AddNamedSystem("servo [x; x_d; xdd_d]", Multiplexer_[T]([2 * n, 2 * n, n]))
    gain = builder.AddNamedSystem(f"servo {law}", MatrixGain_[T](_linear_servo_matrix(kp, kv)))
    builder.Connect(feedforward.get_output_port(), inputs.get_input_port(2))
    builder.Connect(inputs.get_output_port(), gain.get_input_port())
    return _LinearServoBlocks(inputs.get_input_port(0), inputs.get_input_port(1),
                              feedforward.get_input_port(), gain.get_output_port())


class _ServoInputs:
    """Accessors of a Diagram's servo inputs ``estimated_state``, ``desired_state``, ``desired_acceleration``."""

    def get_input_port_estimated_state(self):
        return self.GetInputPort("estimated_state")

    def get_input_port_desired_state(self):
        return self.GetInputPort("desired_state")

    def get_input_port_desired_acceleration(self):
        return self.GetInputPort("desired_acceleration")


@TemplateClass.define("LinearUnitMassServo_", param_list=[(float,), (AutoDiffXd,)])
def LinearUnitMassServo_(param):
    T, = param

    class Impl(Diagram_[T], _ServoInputs):
        """Unit-mass tracking servo without an integral, from Drake's C++ blocks (7.35).

        Computes, per axis,

            f' = xdd_d - k'_v (xd - xd_d) - k'_p (x - x_d),

        the law of :class:`UnitMassServo` with k'_i = 0, continuous.  The law
        is linear in its inputs,

            f' = K [x; xd; x_d; xd_d; xdd_d],
            K = [-diag(k'_p)  -diag(k'_v)  diag(k'_p)  diag(k'_v)  I],

        so it is a ``Multiplexer`` into a ``MatrixGain`` K, Drake's C++ blocks.
        ``desired_acceleration`` passes through Drake's
        ``PassThrough``, whose output is zero while its input is unconnected:
        as with :class:`UnitMassServo`, leaving it unconnected gives the
        goal-position law of 7.3.1.  Use :class:`UnitMassServo` for the PID
        law (7.43), anti-windup or a sampled servo.  Converts to AutoDiffXd
        (every block is Drake's).  ``ComputedTorqueController`` uses these
        blocks whenever k'_i = 0.

        .. pydrake_system::

            name: LinearUnitMassServo
            input_ports:
            - estimated_state
            - desired_state
            - desired_acceleration (optional)
            output_ports:
            - commanded_acceleration

        Args:
            num_dofs, omega, zeta, kp, kv: As for :class:`UnitMassServo`.

        Raises:
            ValueError: A bad size or gain (see :func:`servo_gains`).

        Example::

            servo = builder.AddSystem(LinearUnitMassServo(2, omega=10.0))
        """

        def __init__(self, num_dofs, *, omega=None, zeta=1.0, kp=None, kv=None):
            Diagram_[T].__init__(self)
            n = check_size("num_dofs", num_dofs)
            self._n = n
            self._kp, self._kv, self._ki = servo_gains(n, omega=omega, zeta=zeta, kp=kp, kv=kv)
            builder = DiagramBuilder_[T]()
            blocks = _add_linear_servo(builder, T, self._kp, self._kv)
            for name in ("estimated_state", "desired_state", "desired_acceleration"):
                builder.ExportInput(getattr(blocks, name), name)
            builder.ExportOutput(blocks.commanded_acceleration, "commanded_acceleration")
            builder.BuildInto(self)
            self.set_name("linear unit-mass servo")

        def ToAutoDiffXd(self):
            """This servo for AutoDiffXd (inside a larger Diagram, Drake's own
            conversion gives a plain Diagram with the same ports and blocks)."""
            return LinearUnitMassServo_[AutoDiffXd](self._n, kp=self._kp, kv=self._kv)

        def get_output_port_commanded_acceleration(self):
            return self.GetOutputPort("commanded_acceleration")

        @property
        def gains(self):
            """The unit-mass gains (k'_p, k'_v, k'_i) as float arrays (k'_i is zero)."""
            return self._kp.copy(), self._kv.copy(), self._ki.copy()

        @property
        def gain_matrix(self):
            """K of f' = K [x; xd; x_d; xd_d; xdd_d], n x 5n."""
            return _linear_servo_matrix(self._kp, self._kv)

        @property
        def sampling_period(self):
            """None: this servo is a continuous law."""
            return None

    return Impl


LinearUnitMassServo = LinearUnitMassServo_[None]
