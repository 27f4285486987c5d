# Building, simulating and logging a closed loop; divergence, bad inputs and saturation are reported.
"""Closed-loop simulation with named logs.

:class:`LoopBuilder` wraps a ``DiagramBuilder``: it adds named systems and
named ``VectorLogSink`` logs, and builds a :class:`ControlLoop`.  A
ControlLoop simulates with Drake's ``Simulator`` and returns a
:class:`~drake_manip.loops.results.SimulationResult` of named time series, which
save to ``.npz`` and ``.csv``.  A run that diverges (a state, velocity or actuation
past its limit or not finite, a collapsed integration step, an exhausted wall-clock
budget) stops with :class:`~drake_manip.loops.divergence.SimulationDiverged`, whose
message says when, why and which signal, and which keeps what was logged until then.
A NaN input or an unconnected port is found before the first step
(:class:`~drake_manip.loops.divergence.NonFiniteInput`, ``UnconnectedInput``).  An
actuator whose command reached its effort limit is reported in the result's
``saturation`` and by one :class:`~drake_manip.loops.divergence.ActuatorSaturationWarning`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace

import numpy as np
from pydrake.systems.analysis import GetIntegrationSchemes, ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from .._checks import MIN_PERIOD, check_period, check_positive, check_size
from .divergence import (ActuatorSaturationWarning, DivergenceMonitor, NonFiniteInput,
                         SimulationDiverged, UnconnectedInput, check_inputs, current_limits,
                         simulation_limits, unconnected_input)
from .results import Signal, SimulationResult, check_signal_name, percent

#: The most steps a run may be asked to take by its max_step.
_MAX_STEPS = 1e8

# Drake's schemes without an error estimate: they always run at the maximum step.
_FIXED_STEP_SCHEMES = ("explicit_euler", "runge_kutta2", "semi_explicit_euler")

__all__ = ["ActuatorSaturationWarning", "ControlLoop", "LoopBuilder", "NonFiniteInput", "Signal",
           "SimulationDiverged", "SimulationResult", "UnconnectedInput", "simulation_limits"]


def check_delay(delay, delay_steps) -> tuple[float | None, int]:
    """Returns a checked delay [s] and number of delay-line samples N, each sample at least 1 us.

    Args:
        delay: None (no delay) or the delay in s, at least 1 us.
        delay_steps: N, a positive integer; the line samples every delay / N seconds, which
            must be at least 1 us too.

    Raises:
        ValueError: A delay or a sample period delay / N below 1 us, or a bad N.
    """
    if delay is None:
        return None, delay_steps
    delay = check_period("delay", delay)
    delay_steps = check_size("delay_steps", delay_steps)
    if delay / delay_steps < MIN_PERIOD:
        raise ValueError(
            f"delay / delay_steps must be at least {MIN_PERIOD:g} s, got {delay!r} / {delay_steps} = "
            f"{delay / delay_steps!r}: the delay line would update over {1 / MIN_PERIOD:.0e} times "
            "per simulated second (use fewer delay_steps)")
    return delay, delay_steps


def check_log_period(log_period) -> float | None:
    """Returns None (log every step) or a log period [s] of at least 1 us.

    Args:
        log_period: None or the period in s.
    """
    return None if log_period is None else check_period("log_period", log_period)


class LoopBuilder:
    """A DiagramBuilder that also keeps named logs.

    Args:
        name: The Diagram's name (shown at the top of its Graphviz picture).

    Example::

        loop = LoopBuilder("PD on a slide")
        plant = loop.add("plant", make_plant("prismatic_1dof")[0])
        pd = loop.add("PD", PDController(16.0, 8.0, num_dofs=1))
        loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
        ...
        loop.log("state", plant.get_state_output_port(), ("x", "xdot"))
        result = loop.build(plant).simulate(2.0, positions=[0.1])
    """

    def __init__(self, name: str):
        if not isinstance(name, str) or not name:
            raise ValueError(f"name must be a non-empty string, got {name!r}")
        self.name = name
        self.builder = DiagramBuilder()
        self._logs: dict[str, tuple] = {}

    def add(self, name: str, system):
        """Adds ``system`` under ``name`` and returns it."""
        return self.builder.AddNamedSystem(name, system)

    def connect(self, src, dst):
        """Connects output port ``src`` to input port ``dst``.

        Raises:
            ValueError: The ports' sizes differ (the message names both systems and ports; a
                controller's ports take their sizes from its control model).
        """
        if src.get_data_type() == dst.get_data_type() and src.size() != dst.size():
            out, into = src.get_system(), dst.get_system()
            raise ValueError(
                f"cannot connect {out.get_name()}.{src.get_name()} (size {src.size()}) to "
                f"{into.get_name()}.{dst.get_name()} (size {dst.size()}): a controller's ports take "
                f"their sizes from its control model, which must be a model of the plant it drives")
        self.builder.Connect(src, dst)

    def log(self, name: str, port, labels=None, *, publish_period: float | None = None):
        """Logs an output port under ``name``.

        Args:
            name: Signal name in the result (also the logger's system name and, saved,
                a file name: see :func:`~drake_manip.loops.results.check_signal_name`).
            port: A vector-valued output port.
            labels: Column names (default: ``<port>[i]``).
            publish_period: Sample period [s], at least 1 us; None logs every simulator step.
        """
        check_signal_name(name)
        if name in self._logs:
            raise ValueError(f"a log named {name!r} exists already")
        n = port.size()
        labels = tuple(labels) if labels is not None else tuple(
            f"{port.get_name()}[{i}]" for i in range(n))
        if len(labels) != n:
            raise ValueError(f"labels must have {n} entries for port '{port.get_name()}', got {len(labels)}")
        if publish_period is None:
            sink = LogVectorOutput(port, self.builder)
        else:
            sink = LogVectorOutput(port, self.builder, check_period("publish_period", publish_period))
        sink.set_name(f"log {name}")
        self._logs[name] = (sink, labels)
        return sink

    def build(self, plant, **info) -> "ControlLoop":
        """Builds the Diagram.

        Args:
            plant: The simulated MultibodyPlant (its state is watched for divergence).
            **info: Anything the figure wants to keep beside the diagram
                (gains, predicted values), available as ``loop.info``.
        """
        diagram = self.builder.Build()
        diagram.set_name(self.name)
        return ControlLoop(diagram, plant, dict(self._logs), dict(info))


@dataclass
class ControlLoop:
    """A built closed-loop Diagram, its simulated plant and its logs (made by :meth:`LoopBuilder.build`).

    Args:
        diagram: The built Diagram.
        plant: Its MultibodyPlant, whose state is set and watched.
        logs: ``{name: (VectorLogSink, labels)}``.
        info: What the builder kept beside the diagram (gains, predictions).
    """

    diagram: object
    plant: object
    logs: dict
    info: dict = field(default_factory=dict)

    def system(self, name: str):
        """The subsystem called ``name``."""
        return self.diagram.GetSubsystemByName(name)

    def create_context(self, *, positions=None, velocities=None):
        """A default Context with the plant's positions and velocities set."""
        context = self.diagram.CreateDefaultContext()
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        if positions is not None:
            self.plant.SetPositions(plant_context, _vector("positions", positions, self.plant.num_positions()))
        if velocities is not None:
            self.plant.SetVelocities(plant_context, _vector("velocities", velocities, self.plant.num_velocities()))
        return context

    def simulate(self, duration: float, *, positions=None, velocities=None, context=None,
                 integrator: str = "runge_kutta3", accuracy: float = 1e-6,
                 max_step: float | None = None, fixed_step: bool = False,
                 divergence_limit: float | None = None, rate_limit: float | None = None,
                 torque_limit: float | None = None, min_step: float | None = None,
                 max_wall_time: float | None = None, monitor: bool = True) -> SimulationResult:
        """Simulates for ``duration`` seconds and returns the logs.

        The limits left None take their defaults (see
        :class:`~drake_manip.loops.divergence.SimulationLimits`), or those of an enclosing
        :func:`~drake_manip.loops.divergence.simulation_limits` block.

        Args:
            duration: Simulated time [s].
            positions: Initial plant positions (default: the plant's default).
            velocities: Initial plant velocities (default: the plant's default).
            context: A prepared root Context instead (e.g. with controller state set).
            integrator: Drake integrator scheme ("runge_kutta3", "runge_kutta5",
                "implicit_euler", ...), used for continuous state.
            accuracy: Target accuracy of error-controlled integrators.
            max_step: Largest integration step [s] (default: min(0.1 s, duration / 50)), at
                least duration / 1e8.
            fixed_step: Run the integrator at ``max_step`` without error control.
            divergence_limit: A plant state entry whose magnitude passes this (default 1e6),
                or a non-finite one, stops the run.
            rate_limit: A generalized velocity whose magnitude passes this [rad/s or m/s]
                (default 1e4) stops the run.
            torque_limit: An actuation or applied generalized force entry whose magnitude
                passes this [N m or N] (default 1e9), or a non-finite one, stops the run.
            min_step: The step-collapse floor [s]: 2000 consecutive steps averaging less
                stop the run (default: 1e-6 of ``duration``, at most 1e-6 s and half of ``max_step``).
            max_wall_time: Wall-clock budget [s] (default: none).
            monitor: Watch the run after every step (the limits above and the actuators'
                saturation; a small per-step cost).

        Returns:
            The :class:`~drake_manip.loops.results.SimulationResult`; its ``saturation``
            gives each actuator's fraction of the run at its effort limit.

        Raises:
            SimulationDiverged: The run passed a limit above, or the integrator failed.
            NonFiniteInput: A NaN or inf on an input port at the start.
            UnconnectedInput: A required input port is not connected.
            ValueError: A non-positive duration, accuracy or limit, a max_step that is not
                positive or would need over 1e8 steps, an unknown
                integrator, or positions or velocities of the wrong length or not finite.

        Example::

            result = loop.simulate(2.0, positions=[0.1], max_wall_time=30.0)
            result.saturation   # {"x_actuator": 0.0}
        """
        duration = check_positive("duration", duration)
        schemes = GetIntegrationSchemes()
        if integrator not in schemes:
            raise ValueError(f"integrator must be one of {schemes}, got {integrator!r}")
        check_positive("accuracy", accuracy)
        given = dict(divergence_limit=divergence_limit, rate_limit=rate_limit,
                     torque_limit=torque_limit, min_step=min_step, max_wall_time=max_wall_time)
        limits = replace(current_limits(), **{k: v for k, v in given.items() if v is not None})
        if max_step is not None:
            check_positive("max_step", max_step, unit="s")
            if duration / max_step > _MAX_STEPS:
                raise ValueError(
                    f"max_step must be at least duration / {_MAX_STEPS:.0e} = {duration / _MAX_STEPS:g} s, "
                    f"got {max_step!r}: the run would take over {_MAX_STEPS:.0e} steps")
        if context is None:
            context = self.create_context(positions=positions, velocities=velocities)
        elif positions is not None or velocities is not None:
            raise ValueError("give either context or positions/velocities, not both")
        for sink, _ in self.logs.values():
            sink.FindMutableLog(context).Clear()
        simulator = Simulator(self.diagram, context)
        step = max_step if max_step is not None else 0.1
        ResetIntegratorFromFlags(simulator, integrator, step)
        sim_integrator = simulator.get_mutable_integrator()
        if integrator not in _FIXED_STEP_SCHEMES:
            sim_integrator.set_target_accuracy(accuracy)
            sim_integrator.set_fixed_step_mode(bool(fixed_step))
        if max_step is None:
            step = min(0.1, duration / 50.0)
            sim_integrator.set_maximum_step_size(step)
        watch = DivergenceMonitor(self.diagram, self.plant, limits, duration=duration, max_step=step)
        start = context.get_time()
        try:
            simulator.Initialize()
            check_inputs(self.diagram, context)  # after the initialization events set the state
            if monitor:
                watch.start(context)
                simulator.set_monitor(watch.check)
            simulator.AdvanceTo(start + duration)
        except RuntimeError as err:
            result = self._collect(context, watch if monitor else None)
            if watch.failure:
                raise SimulationDiverged(watch.failure["message"], result=result,
                                         **watch.failure["where"]) from None
            unconnected = unconnected_input(err)
            if unconnected is not None:
                raise unconnected from None
            t = context.get_time()
            state, signal, value = self._describe_state(context)
            raise SimulationDiverged(
                f"simulation of '{self.diagram.get_name()}' failed at t = {t:.6g} s "
                f"with plant state {state}: {err}",
                time=t, signal=signal, value=value, result=result) from err
        result = self._collect(context, watch if monitor else None)
        if result.saturated:
            which = ", ".join(f"{name} {percent(frac)} %" for name, frac in result.saturated.items())
            warnings.warn(ActuatorSaturationWarning(
                f"simulation of '{self.diagram.get_name()}': actuators at their effort limits for "
                f"part of the run ({which}); the plant clamped the commanded torques "
                "(see result.saturation)"), stacklevel=2)
        return result

    def _describe_state(self, root_context, max_entries=8):
        """The plant state as "name = value, ..." and its first non-finite entry."""
        plant = self.plant
        names = plant.GetStateNames(add_model_instance_prefix=False)
        x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(root_context))
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            i = int(bad[0])
            return f"{names[i]} = {x[i]:.6g}", names[i], float(x[i])
        text = ", ".join(f"{n} = {v:.6g}" for n, v in zip(names[:max_entries], x[:max_entries]))
        if len(names) > max_entries:
            text += ", ..."
        return text, None, None

    def _collect(self, context, watch=None) -> SimulationResult:
        signals = {}
        for name, (sink, labels) in self.logs.items():
            log = sink.FindLog(context)
            signals[name] = Signal(np.array(log.sample_times(), copy=True),
                                   np.array(log.data(), copy=True).T, labels)
        saturation = watch.saturation() if watch is not None else {}
        return SimulationResult(signals, float(context.get_time()), saturation)


def _vector(name, value, size):
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.shape != (size,):
        raise ValueError(f"{name} must have length {size}, got shape {arr.shape}")
    # MultibodyPlant aborts the process (not an exception) on a non-finite state.
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr
