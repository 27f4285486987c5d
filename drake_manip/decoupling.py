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
recursive Newton-Euler pass, ``CalcInverseDynamics(q, q', tau')``, with the
control model's force elements (gravity, springs, joint damping) evaluated by
``CalcForceElementsContribution``: M^ is never formed.  Reflected rotor
inertia eta^2 I_m of the model's actuators is part of M^.
"""

from __future__ import annotations

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import MultibodyForces_
from pydrake.systems.framework import LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem

from ._checks import check_sampling_period
from .control_model import ControlModel, actuation_pseudoinverse, check_control_model

__all__ = ["JointSpaceDecoupling", "JointSpaceDecoupling_"]


class _ModelState:
    """A control model's Context and the MultibodyForces of its force elements (one cache entry)."""

    __slots__ = ("model", "context", "forces")

    def __init__(self, model, forces_type):
        self.model = model
        self.context = model.CreateDefaultContext()
        self.forces = forces_type(model)

    def __deepcopy__(self, memo):
        # Cloning a system Context clones its cache values: an exact, independent copy.
        copy = _ModelState(self.model, type(self.forces))
        copy.context.SetTimeStateAndParametersFrom(self.context)
        copy.forces.SetZero()
        copy.forces.AddInForces(self.forces)
        return copy


@TemplateSystem.define("JointSpaceDecoupling_", T_list=[float, AutoDiffXd])
def JointSpaceDecoupling_(T):
    class Impl(LeafSystem_[T], ControlModel):
        """Dynamic decoupling tau = M^(q) tau' + v^(q, q') + g^(q) (7.64).

        ``commanded_acceleration`` is the unit-mass command tau' (the servo's
        output, 7.67); ``estimated_state`` is [q; v].  The law is evaluated as
        the control model's inverse dynamics with the desired generalized
        acceleration tau' and the model's force elements, which is (7.64)
        exactly (plus the model's joint damping b^ v, when it has any).
        ``actuation`` is u = B^+ tau for the model's actuation matrix B (the
        identity for the chapter's arms).

        The control model's Context and its force elements live in one cache
        entry of this system's Context (each simulation context has its own),
        recomputed only when ``estimated_state`` changes: per new state one
        callback sets q, v and evaluates the force elements, and the output
        is one ``CalcInverseDynamics`` call.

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
                M^, v^, g^ (``drake_manip.models.make_control_model``).
            sampling_period: None for a continuous law; else the period [s]
                of a sampled controller that evaluates (7.64) at every sample
                and holds tau (and u) until the next.

        Raises:
            ValueError: ``control_model`` is not a finalized MultibodyPlant,
                or ``sampling_period`` is not positive.
        """

        def _construct(self, control_model, *, sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            check_control_model(control_model)
            self._period = check_sampling_period(sampling_period)
            self._args = dict(sampling_period=self._period)
            nx = control_model.num_positions() + control_model.num_velocities()
            nv = control_model.num_velocities()
            self._nv = nv

            self._estimated_state = self.DeclareVectorInputPort("estimated_state", nx)
            self._commanded_acceleration = self.DeclareVectorInputPort(
                "commanded_acceleration", nv)
            # The control model's Context and its force elements, in one cache entry (one
            # callback per new estimated state instead of two).
            self._control_model = control_model

            def allocate():
                return AbstractValue.Make(_ModelState(control_model, MultibodyForces_[T]))

            self._model_state_cache = self.DeclareCacheEntry(
                "control_model_state", ValueProducer(allocate=allocate, calc=self._calc_model_state),
                prerequisites_of_calc={
                    self.input_port_ticket(self._estimated_state.get_index())})

            self._Binv = None
            self._identity_actuation = False
            if control_model.num_actuators() > 0:
                try:
                    self._Binv = actuation_pseudoinverse(control_model)
                except ValueError:
                    self._Binv = None
            if self._Binv is not None:
                nu = self._Binv.shape[0]
                self._identity_actuation = (
                    self._Binv.shape == (nv, nv) and np.array_equal(self._Binv, np.eye(nv)))

            if self._period is None:
                tickets = {self.all_input_ports_ticket()}
                self._tau_port = self.DeclareVectorOutputPort(
                    "generalized_force", nv, self._calc_tau, prerequisites_of_calc=tickets)
                if self._Binv is not None:
                    # With B = I, u is tau: one inverse-dynamics pass, not two
                    # calls, for the port a plant's actuation input reads.
                    calc = self._calc_tau if self._identity_actuation else self._calc_u
                    self._u_port = self.DeclareVectorOutputPort(
                        "actuation", nu, calc, prerequisites_of_calc=tickets)
            else:
                self._held_tau = self.DeclareDiscreteState(nv)
                self._tau_port = self.DeclareStateOutputPort("generalized_force", self._held_tau)
                if self._Binv is not None:
                    self._held_u = self.DeclareDiscreteState(nu)
                    self._u_port = self.DeclareStateOutputPort("actuation", self._held_u)
                self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._control_model.ToScalarType[T](),
                            converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._estimated_state

        def get_input_port_commanded_acceleration(self):
            return self._commanded_acceleration

        def get_output_port_generalized_force(self):
            return self._tau_port

        def get_output_port_actuation(self):
            """The actuation u = B^+ tau.

            Raises:
                RuntimeError: The control model is not fully actuated.
            """
            if self._Binv is None:
                raise RuntimeError(
                    "this JointSpaceDecoupling's control model is not fully actuated, "
                    "so it has no actuation output (use generalized_force)")
            return self._u_port

        @property
        def sampling_period(self):
            """The sampling period [s], or None for a continuous law."""
            return self._period

        @property
        def fully_actuated(self):
            """Whether the control model is fully actuated (then there is an ``actuation`` output)."""
            return self._Binv is not None

        def _calc_model_state(self, context, abstract_value):
            state = abstract_value.get_mutable_value()
            self._control_model.SetPositionsAndVelocities(
                state.context, self._estimated_state.Eval(context))
            self._control_model.CalcForceElementsContribution(state.context, state.forces)

        def _control_context(self, context):
            """The control model's Context at this context's estimated state."""
            return self._model_state_cache.Eval(context).context

        def _law(self, context):
            state = self._model_state_cache.Eval(context)
            return self._control_model.CalcInverseDynamics(
                state.context, self._commanded_acceleration.Eval(context), state.forces)

        def _calc_tau(self, context, output):
            output.SetFromVector(self._law(context))

        def _calc_u(self, context, output):
            output.SetFromVector(self._Binv @ self._tau_port.Eval(context))

        def _update(self, context, discrete_state):
            tau = self._law(context)
            discrete_state.get_mutable_vector(self._held_tau).SetFromVector(tau)
            if self._Binv is not None:
                u = tau if self._identity_actuation else self._Binv @ tau
                discrete_state.get_mutable_vector(self._held_u).SetFromVector(u)

    return Impl


JointSpaceDecoupling = JointSpaceDecoupling_[None]
