# The mixin of the LeafSystem controllers: evaluate a law, optionally on a control model, and output it.
"""Control-law systems: how a controller declares its law's outputs.

Each LeafSystem controller of :mod:`drake_manip.control` evaluates a law
``self._law(context)`` (a torque tau, a commanded acceleration f', a desired
state) and outputs it.  :class:`ControlLawSystem` declares that output
once for all of them:

- continuous: a direct-feedthrough output port whose value (cached by Drake)
  is the law at the context;
- sampled (``sampling_period`` h): the law is evaluated when the simulation
  is initialized and then every h seconds, and the output holds it between
  samples (a zero-order hold, as a robot's digital controller does);
- optionally ``actuation`` u = B^+ tau beside a ``generalized_force`` tau,
  computed from the held or cached tau, never by evaluating the law again.

A model-based law reads the estimates M^, v^, g^ from a control model, a
MultibodyPlant the controller owns
(:func:`~drake_manip.robots.control_model.check_control_model`).  Its Context lives in a cache entry of the controller's own Context, so that
every simulation context has its own, with q and v written into it only
when the ``estimated_state`` input changes.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer

__all__ = ["ControlLawSystem"]


class ControlLawSystem:
    """Mixin for a ``LeafSystem_[T]`` that evaluates a control law and outputs it.

    A subclass defines ``_law(self, context)``, the law's value at
    ``context`` (a numpy vector of scalar type T), and calls in its
    constructor, after declaring its input ports:

    - :meth:`_declare_control_model` (model-based laws) with the control
      model and the ``estimated_state`` port; :meth:`_control_context` then
      returns the model's Context at the estimated state;
    - :meth:`_declare_law_output` once, which declares the law's output port
      (and ``actuation``), continuous or sampled.

    The output ports are returned and kept as ``self._law_port`` and
    ``self._actuation_port`` (None without actuation).
    """

    _control_model = None
    _actuation_port = None
    _Binv = None

    def _declare_control_model(self, control_model, estimated_state_port):
        """Declares the cache entry that holds ``control_model``'s Context.

        Args:
            control_model: A finalized MultibodyPlant of the system's scalar type.
            estimated_state_port: The input port [q; v] the Context follows.
        """
        self._control_model = control_model
        self._model_state_port = estimated_state_port
        model_context = control_model.CreateDefaultContext()
        self._control_context_cache = self.DeclareCacheEntry(
            "control_model_context",
            ValueProducer(allocate=AbstractValue.Make(model_context).Clone,
                          calc=self._calc_control_context),
            prerequisites_of_calc={self.input_port_ticket(estimated_state_port.get_index())})

    def _calc_control_context(self, context, abstract_value):
        self._control_model.SetPositionsAndVelocities(
            abstract_value.get_mutable_value(), self._model_state_port.Eval(context))

    def _control_context(self, context):
        """The control model's Context with q and v from ``estimated_state``."""
        return self._control_context_cache.Eval(context)

    @property
    def control_model(self):
        """The MultibodyPlant whose estimates this controller uses (None for model-free laws)."""
        return self._control_model

    def _declare_law_output(self, name, size, sampling_period=None, *, actuation_inverse=None,
                            prerequisites=None, on_sample=None):
        """Declares the output ``name`` = ``self._law(context)`` (and ``actuation``).

        Args:
            name: The output port's name (``generalized_force`` for a torque).
            size: The law's size.
            sampling_period: None for a continuous law; else the period [s]
                of a sampled one, whose first sample is taken at
                initialization.
            actuation_inverse: B^+ (num_actuators x size) to also declare
                ``actuation`` u = B^+ tau, or None.
            prerequisites: Tickets the continuous law depends on (default:
                every input port); add ``xc_ticket()`` for a law that reads
                continuous state.
            on_sample: For a sampled law with discrete state of its own (an
                integral): ``on_sample(context, discrete_state)`` runs at
                every periodic sample after the output is held, not at
                initialization.

        Returns:
            The law's output port.
        """
        self._Binv = actuation_inverse
        self._Binv_is_identity = (actuation_inverse is not None
                                  and actuation_inverse.shape == (size, size)
                                  and np.array_equal(actuation_inverse, np.eye(size)))
        num_u = None if actuation_inverse is None else actuation_inverse.shape[0]
        if sampling_period is None:
            tickets = ({self.all_input_ports_ticket()} if prerequisites is None
                       else set(prerequisites))
            self._law_port = self.DeclareVectorOutputPort(
                name, size, self._calc_law_output, prerequisites_of_calc=tickets)
            if num_u is not None:
                self._actuation_port = self.DeclareVectorOutputPort(
                    "actuation", num_u, self._calc_actuation, prerequisites_of_calc=tickets)
            return self._law_port
        self._held_law = self.DeclareDiscreteState(size)
        self._held_u = None if num_u is None else self.DeclareDiscreteState(num_u)
        self._on_sample = on_sample
        self.DeclareInitializationDiscreteUpdateEvent(self._hold_law)
        self.DeclarePeriodicDiscreteUpdateEvent(sampling_period, 0.0, self._sample_law)
        self._law_port = self.DeclareStateOutputPort(name, self._held_law)
        if num_u is not None:
            self._actuation_port = self.DeclareStateOutputPort("actuation", self._held_u)
        return self._law_port

    def _actuation_of(self, tau):
        return tau if self._Binv_is_identity else self._Binv @ tau

    def _calc_law_output(self, context, output):
        output.SetFromVector(self._law(context))

    def _calc_actuation(self, context, output):
        output.SetFromVector(self._actuation_of(self._law_port.Eval(context)))

    def _hold_law(self, context, discrete_state):
        value = self._law(context)
        discrete_state.get_mutable_vector(self._held_law).SetFromVector(value)
        if self._held_u is not None:
            discrete_state.get_mutable_vector(self._held_u).SetFromVector(self._actuation_of(value))

    def _sample_law(self, context, discrete_state):
        self._hold_law(context, discrete_state)
        if self._on_sample is not None:
            self._on_sample(context, discrete_state)
