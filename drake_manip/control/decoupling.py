# Joint-space dynamic decoupling tau = M^(q) tau' + v^(q, q') + g^(q), the model-based portion of (7.64).
"""Joint-space dynamic decoupling, the model-based portion of section 7.6.2.

.. math::

    \\tau = \\hat M(q)\\, \\tau' + \\hat v(q, \\dot q) + \\hat g(q)   \\qquad (7.64)

Applied to the robot M(q) q'' + v(q, q') + g(q) = tau (7.63) it leaves

.. math::

    \\ddot q = M^{-1} \\hat M\\, \\tau' + M^{-1} [(\\hat v - v) + (\\hat g - g)]   \\qquad (7.65)

and with perfect estimates the unit masses q'' = tau' (7.66), one per joint.
The estimates are those of a *control model*, a MultibodyPlant that may
differ from the simulated one.  The whole right-hand side of (7.64) is one
recursive Newton-Euler pass of the control model with the desired
acceleration tau' and the model's force elements (gravity, springs, joint
damping): Drake's C++ ``InverseDynamics`` in its ``kInverseDynamics`` mode,
which keeps the control model's Context in a cache entry.  M^ is never
formed; reflected rotor inertia eta^2 I_m of the model's actuators is part
of M^.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_template import TemplateClass
from pydrake.multibody.plant import MultibodyPlant_
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder_, Diagram_
from pydrake.systems.primitives import MatrixGain_, ZeroOrderHold_

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import check_sampling_period
from ..robots.control_model import actuation_pseudoinverse, check_control_model

__all__ = ["JointSpaceDecoupling", "JointSpaceDecoupling_"]


def _inverse_dynamics(T, control_model):
    """Drake's C++ ``InverseDynamics`` (kInverseDynamics) of ``control_model``, for scalar ``T``.

    pydrake binds the constructor for float only.  For AutoDiffXd the float
    system of a float copy of the model is scalar-converted by Drake, which
    gives an ``InverseDynamics<AutoDiffXd>`` owning its converted copy of the
    model (the same system a closed loop's ``ToAutoDiffXd()`` makes).
    """
    mode = InverseDynamics.InverseDynamicsMode.kInverseDynamics
    if T is float:
        return InverseDynamics(control_model, mode)
    # The float copy must live until the conversion has copied it (the float
    # system only refers to it).
    float_model = control_model.ToScalarType[float]()
    float_law = InverseDynamics(float_model, mode)
    return float_law.ToAutoDiffXd()


class _DecouplingBlocks(NamedTuple):
    """The ports of the decoupling's blocks in a DiagramBuilder (see :func:`_add_decoupling`)."""

    estimated_state: object
    commanded_acceleration: object
    generalized_force: object
    actuation: object  # None when the control model is not fully actuated
    inverse_dynamics: object


def _actuation_inverse(control_model):
    """B^+ of a fully actuated control model, else None."""
    if control_model.num_actuators() == 0:
        return None
    try:
        return actuation_pseudoinverse(control_model)
    except ValueError:
        return None


def _add_decoupling(builder, T, control_model, sampling_period):
    """Adds the blocks of (7.64) to ``builder``: InverseDynamics [-> ZeroOrderHold] [-> B^+].

    One implementation for :class:`JointSpaceDecoupling` and for controllers
    that lay its blocks out in their own Diagram.

    Returns:
        The :class:`_DecouplingBlocks` ports; the two inputs are not yet
        connected or exported.
    """
    nv = control_model.num_velocities()
    Binv = _actuation_inverse(control_model)
    law = builder.AddNamedSystem("decoupling M^ tau' + v^ + g^ (7.64)",
                                 _inverse_dynamics(T, control_model))
    tau = law.GetOutputPort("generalized_force")
    if sampling_period is not None:
        hold = builder.AddNamedSystem("zero-order hold tau", ZeroOrderHold_[T](sampling_period, nv))
        builder.Connect(tau, hold.get_input_port())
        tau = hold.get_output_port()
    u = None
    if Binv is not None:
        if Binv.shape == (nv, nv) and np.array_equal(Binv, np.eye(nv)):
            u = tau
        else:
            to_u = builder.AddNamedSystem("u = B^+ tau", MatrixGain_[T](Binv))
            builder.Connect(tau, to_u.get_input_port())
            u = to_u.get_output_port()
    return _DecouplingBlocks(law.GetInputPort("estimated_state"),
                            law.GetInputPort("desired_acceleration"), tau, u, law)


@TemplateClass.define("JointSpaceDecoupling_", param_list=[(float,), (AutoDiffXd,)])
def JointSpaceDecoupling_(param):
    T, = param

    class Impl(Diagram_[T]):
        """Dynamic decoupling tau = M^(q) tau' + v^(q, q') + g^(q) (7.64).

        ``commanded_acceleration`` is the unit-mass command tau' (the servo's
        output, 7.67); ``estimated_state`` is [q; v].  The law is Drake's C++
        ``InverseDynamics`` of the control model (mode ``kInverseDynamics``):
        ``CalcInverseDynamics(q, q', tau')`` with the model's force elements,
        which is (7.64) exactly (plus the model's joint damping b^ v, when it
        has any).  ``actuation`` is u = B^+ tau for the model's actuation
        matrix B: the same port as ``generalized_force`` when B is the
        identity (the chapter's arms), else a ``MatrixGain`` B^+.

        The system is a small Diagram of Drake's C++ blocks; the control
        model's Context lives in ``InverseDynamics``' cache (each simulation
        context has its own).  A closed loop holding it converts to AutoDiffXd for
        ``Linearize`` (Drake's ``InverseDynamics`` scalar-converts, copying
        its control model); ``JointSpaceDecoupling_[AutoDiffXd]`` takes an
        AutoDiffXd control model and evaluates the law on such a copy.

        With a ``sampling_period`` a ``ZeroOrderHold`` holds tau: at every
        sample it takes (7.64) of that instant's inputs and holds it until
        the next sample (zero before the first, at t = 0).

        .. pydrake_system::

            name: JointSpaceDecoupling
            input_ports:
            - estimated_state
            - commanded_acceleration
            output_ports:
            - generalized_force
            - actuation

        Args:
            control_model: A finalized MultibodyPlant holding the estimates
                M^, v^, g^ (``drake_manip.robots.models.make_control_model``), of
                this system's scalar type.  It must outlive this system.
            sampling_period: None for a continuous law; else the period [s]
                of a sampled controller that evaluates (7.64) at every sample
                and holds tau (and u) until the next.

        Raises:
            ValueError: ``control_model`` is not a finalized MultibodyPlant
                of this scalar type, or ``sampling_period`` is not positive.

        Example::

            decoupling = builder.AddSystem(JointSpaceDecoupling(control_model))
            builder.Connect(plant.get_state_output_port(), decoupling.get_input_port_estimated_state())
            builder.Connect(servo.get_output_port_commanded_acceleration(),
                            decoupling.get_input_port_commanded_acceleration())
            builder.Connect(decoupling.get_output_port_actuation(), plant.get_actuation_input_port())
        """

        def __init__(self, control_model, *, sampling_period=None):
            Diagram_[T].__init__(self)
            check_control_model(control_model)
            if not isinstance(control_model, MultibodyPlant_[T]):
                raise ValueError(
                    f"control_model must be a MultibodyPlant of scalar type {T.__name__}, "
                    f"got {type(control_model).__name__}")
            self._period = check_sampling_period(sampling_period)
            self._control_model = control_model
            builder = DiagramBuilder_[T]()
            blocks = _add_decoupling(builder, T, control_model, self._period)
            self._fully_actuated = blocks.actuation is not None
            builder.ExportInput(blocks.estimated_state, "estimated_state")
            builder.ExportInput(blocks.commanded_acceleration, "commanded_acceleration")
            builder.ExportOutput(blocks.generalized_force, "generalized_force")
            if self._fully_actuated:
                builder.ExportOutput(blocks.actuation, "actuation")
            builder.BuildInto(self)
            self.set_name("joint-space decoupling")

        def ToAutoDiffXd(self):
            """This decoupling for AutoDiffXd, on the AutoDiffXd copy of its control model.

            (Inside a larger Diagram, Drake's own conversion gives a plain
            Diagram with the same ports and blocks.)
            """
            return JointSpaceDecoupling_[AutoDiffXd](
                self._control_model.ToScalarType[AutoDiffXd](), sampling_period=self._period)

        def get_input_port_estimated_state(self):
            return self.GetInputPort("estimated_state")

        def get_input_port_commanded_acceleration(self):
            return self.GetInputPort("commanded_acceleration")

        def get_output_port_generalized_force(self):
            return self.GetOutputPort("generalized_force")

        def get_output_port_actuation(self):
            """The actuation u = B^+ tau.

            Raises:
                RuntimeError: The control model is not fully actuated.
            """
            if not self._fully_actuated:
                raise RuntimeError(
                    "this JointSpaceDecoupling's control model is not fully actuated, "
                    "so it has no actuation output (use generalized_force)")
            return self.GetOutputPort("actuation")

        @property
        def control_model(self):
            """The MultibodyPlant whose estimates this decoupling uses."""
            return self._control_model

        @property
        def sampling_period(self):
            """The sampling period [s], or None for a continuous law."""
            return self._period

        @property
        def fully_actuated(self):
            """Whether the control model is fully actuated (then there is an ``actuation`` output)."""
            return self._fully_actuated

    return Impl


JointSpaceDecoupling = JointSpaceDecoupling_[None]
