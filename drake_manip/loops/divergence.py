# Watching a running simulation: divergence limits, step collapse, wall-clock budget, saturation, bad inputs.
"""What stops a simulation, and what it records on the way.

A :class:`ControlLoop` simulation is watched after every integrator step by a
:class:`DivergenceMonitor`, which stops it with :class:`SimulationDiverged` when

- a plant state entry is not finite or passes ``divergence_limit``;
- a generalized velocity passes ``rate_limit`` (rad/s or m/s);
- the plant's actuation or applied generalized force input passes ``torque_limit`` (N m or N)
  or is not finite (both read every millisecond of simulated time, or every 1/1000 of a
  shorter run);
- the integration step collapses: ``collapse_steps`` consecutive steps averaged less than
  ``min_step`` seconds (by default 1e-6 of the duration, at most 1 us: the run would take over a
  million steps per simulated second, or over a million in all);
- the run took longer than ``max_wall_time`` seconds of wall-clock time, or the
  :func:`simulation_limits` block it runs in used up its own ``max_wall_time``.

The monitor also adds up, per actuator, the time its command was at or beyond the
JointActuator's effort limit (where MultibodyPlant clamps it): the result's ``saturation``.

Failures that are not divergences have their own errors, found before the first step:
:class:`NonFiniteInput` (a NaN or inf reaching an input port) and :class:`UnconnectedInput`
(a required input port left unconnected).

:func:`simulation_limits` sets the defaults of every ``simulate()`` run inside it::

    with simulation_limits(max_wall_time=60.0):
        figure.run()   # every simulate() inside stops once the block has run 60 s
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import re
import time
from dataclasses import dataclass, replace

import numpy as np
from pydrake.systems.framework import EventStatus, PortDataType

from .._checks import check_positive, check_size

__all__ = ["ActuatorSaturationWarning", "DivergenceMonitor", "NonFiniteInput", "SimulationDiverged",
           "SimulationLimits", "UnconnectedInput", "check_inputs", "simulation_limits",
           "unconnected_input"]


class SimulationDiverged(RuntimeError):
    """A simulation left the finite range, passed a divergence limit, or could not progress.

    Args:
        message: What diverged, when (the exception's text).
        time: Simulation time [s] at which the divergence was detected.
        signal: Name of the offending signal (a state entry, an actuation entry, ``"step size"``
            or ``"wall time"``).
        value: Its value then.
        result: The :class:`~drake_manip.loops.results.SimulationResult` logged up to that time.
        reason: ``"not finite"``, ``"state limit"``, ``"rate limit"``, ``"torque limit"``,
            ``"step collapse"``, ``"wall time"`` or ``"integrator"``.
    """

    def __init__(self, message, *, time, signal, value, result, reason="integrator"):
        super().__init__(message)
        self.time, self.signal, self.value, self.result = time, signal, value, result
        self.reason = reason


class NonFiniteInput(ValueError):
    """A NaN or inf reached an input port before the first step: a bad input, not a divergence.

    Args:
        message: The exception's text, naming the system and the port.
        system: The system's path in the Diagram.
        port: The input port's name.
        value: The port's value.
    """

    def __init__(self, message, *, system, port, value):
        super().__init__(message)
        self.system, self.port, self.value = system, port, value


class UnconnectedInput(ValueError):
    """A system's required input port is not connected.

    Args:
        message: The exception's text, naming the system and the port.
        system: The system's path in the Diagram.
        port: The input port's name.
    """

    def __init__(self, message, *, system, port):
        super().__init__(message)
        self.system, self.port = system, port


class ActuatorSaturationWarning(UserWarning):
    """An actuator's command reached its effort limit, where the plant clamps it."""


@dataclass(frozen=True)
class SimulationLimits:
    """The limits a simulation is watched against (see the module's text).

    Args:
        divergence_limit: Largest |x| of a plant state entry.
        rate_limit: Largest |v| of a generalized velocity [rad/s or m/s].
        torque_limit: Largest |u| of the plant's actuation and applied generalized force inputs
            [N m or N].
        min_step: Floor of the average integration step [s] (None: 1e-6 of the duration, at most 1e-6 s).
        collapse_steps: Number of consecutive steps averaged against ``min_step``.
        max_wall_time: Wall-clock budget of one run [s] (None: no budget).
        deadline: ``time.perf_counter()`` value at which every run stops (None: none), set by
            :func:`simulation_limits`.
    """

    divergence_limit: float = 1e6
    rate_limit: float = 1e4
    torque_limit: float = 1e9
    min_step: float | None = None
    collapse_steps: int = 2000
    max_wall_time: float | None = None
    deadline: float | None = None

    def __post_init__(self):
        for name in ("divergence_limit", "rate_limit", "torque_limit"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("min_step", "max_wall_time"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name), unit="s"))
        object.__setattr__(self, "collapse_steps", check_size("collapse_steps", self.collapse_steps))


_LIMITS: contextvars.ContextVar[SimulationLimits] = contextvars.ContextVar(
    "drake_manip_simulation_limits", default=SimulationLimits())


def current_limits() -> SimulationLimits:
    """The limits in force: the defaults, or those of the innermost :func:`simulation_limits`."""
    return _LIMITS.get()


@contextlib.contextmanager
def simulation_limits(max_wall_time=None, *, divergence_limit=None, rate_limit=None,
                      torque_limit=None, min_step=None, collapse_steps=None):
    """Sets the default limits of every ``simulate()`` inside the block (None keeps a default).

    ``max_wall_time`` is the budget of the whole block: a simulation running when the block
    has used it up stops with :class:`SimulationDiverged`, whatever it was given itself.  For
    the other limits an argument given to ``simulate()`` still wins.

    Args:
        max_wall_time: Wall-clock budget of the block [s] (nested blocks keep the earlier end).
        divergence_limit: Largest |x| of a plant state entry.
        rate_limit: Largest |v| [rad/s or m/s].
        torque_limit: Largest |u| of the actuation and applied generalized forces [N m or N].
        min_step: Floor of the average integration step [s].
        collapse_steps: Number of consecutive steps averaged against ``min_step``.

    Example::

        with simulation_limits(max_wall_time=30.0):
            run_figure(get_figure("fig7_19"), omega=1e4)   # stops with SimulationDiverged
    """
    given = dict(divergence_limit=divergence_limit, rate_limit=rate_limit,
                 torque_limit=torque_limit, min_step=min_step, collapse_steps=collapse_steps)
    outer = _LIMITS.get()
    if max_wall_time is not None:
        end = time.perf_counter() + check_positive("max_wall_time", max_wall_time, unit="s")
        given["deadline"] = end if outer.deadline is None else min(end, outer.deadline)
    limits = replace(outer, **{k: v for k, v in given.items() if v is not None})
    token = _LIMITS.set(limits)
    try:
        yield limits
    finally:
        _LIMITS.reset(token)


_UNCONNECTED = re.compile(r"required InputPort\[\d+\] \((?P<port>[^)]*)\) of System (?P<system>\S+)"
                          r"(?: \((?P<type>[^)]*)\))? is not connected")


def unconnected_input(err: Exception) -> UnconnectedInput | None:
    """The :class:`UnconnectedInput` a Drake error about an unconnected port means, or None.

    Args:
        err: The error Drake raised.
    """
    match = _UNCONNECTED.search(str(err))
    if match is None:
        return None
    system, port = match["system"], match["port"]
    kind = f" ({match['type']})" if match["type"] else ""
    return UnconnectedInput(f"input port '{port}' of system {system}{kind} is not connected; "
                            "connect it before simulating", system=system, port=port)


def _vector_inputs(system, context):
    """``[(port, value)]`` of the connected vector inputs of ``system`` (raises UnconnectedInput)."""
    values = []
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.get_data_type() != PortDataType.kVectorValued:
            continue
        try:
            if not port.HasValue(context):
                continue  # unconnected: its system decides whether it needs it
            values.append((port, np.asarray(port.Eval(context), dtype=float)))
        except RuntimeError as err:
            unconnected = unconnected_input(err)
            if unconnected is None:
                raise
            raise unconnected from None
    return values


def check_inputs(diagram, root_context) -> None:
    """Evaluates every connected vector input once; raises on one not finite or not connected.

    Of the inputs that are not finite, the one named is fed by a system whose own inputs are
    finite: where the NaN or inf comes from.

    Args:
        diagram: The built Diagram.
        root_context: Its root Context, at the start of the run.

    Raises:
        NonFiniteInput: A NaN or inf on an input port (names the system, the port and the
            output feeding it).
        UnconnectedInput: Evaluating an input needs a required port that is not connected.
    """
    bad = []
    for system in diagram.GetSystems():
        for port, value in _vector_inputs(system, system.GetMyContextFromRoot(root_context)):
            if not np.all(np.isfinite(value)):
                bad.append((system, port, value))
    if not bad:
        return
    bad.sort(key=lambda b: type(b[0]).__name__ == "VectorLogSink")  # a consumer that acts first
    feeders = diagram.connection_map()
    troubled = {id(system) for system, _, _ in bad}

    def feeder(system, port):
        source = feeders.get((system, port.get_index()))
        return None if source is None else (source[0], source[0].get_output_port(source[1]))

    origin = next((b for b in bad if (f := feeder(b[0], b[1])) is not None and id(f[0]) not in troubled),
                  bad[0])
    system, port, value = origin
    j = int(np.flatnonzero(~np.isfinite(value))[0])
    path = system.GetSystemPathname()
    source = feeder(system, port)
    fed_by = (f" fed by output '{source[1].get_name()}' of {source[0].GetSystemPathname()}"
              if source is not None else "")
    raise NonFiniteInput(
        f"input port '{port.get_name()}' of system {path}{fed_by} is not finite at "
        f"t = {root_context.get_time():.6g} s: entry {j} is {float(value[j])!r} "
        f"(value {value.tolist()}); a NaN or inf input, not a divergence",
        system=path, port=port.get_name(), value=value)


class DivergenceMonitor:
    """The per-step watch of a simulation: limits, step collapse, wall time, saturation.

    Args:
        diagram: The simulated Diagram (its name is in the messages).
        plant: Its MultibodyPlant.
        limits: The :class:`SimulationLimits`.
        duration: The run's simulated time [s] (sets the default ``min_step``).
        max_step: The integrator's largest step [s]; the step floor stays below half of it.

    Example::

        monitor = DivergenceMonitor(diagram, plant, SimulationLimits(), duration=2.0, max_step=0.04)
        simulator.set_monitor(monitor.check)
    """

    def __init__(self, diagram, plant, limits: SimulationLimits, *, duration, max_step):
        self.diagram_name, self.plant, self.limits = diagram.get_name(), plant, limits
        self.names = plant.GetStateNames(add_model_instance_prefix=False)
        self.nq, self.duration = plant.num_positions(), duration
        # Bounds, efforts and the per-step tests on Python floats: numpy's per-call cost on
        # vectors this short is most of the watch's cost per step.
        self._bounds = ([float(limits.divergence_limit)] * self.nq
                        + [float(min(limits.divergence_limit, limits.rate_limit))] * plant.num_velocities())
        floor = limits.min_step if limits.min_step is not None else 1e-6 * min(duration, 1.0)
        self.min_step = min(floor, 0.5 * max_step)
        self.failure: dict = {}
        actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]
        self.actuator_names = [a.name() for a in actuators]
        self.effort = np.full(plant.num_actuated_dofs(), np.inf)
        for a in actuators:
            self.effort[a.input_start():a.input_start() + a.num_inputs()] = a.effort_limit()
        self.saturated_time = np.zeros(len(self.effort))
        self._efforts = [float(e) for e in self.effort]
        self._saturated = [0.0] * len(self._efforts)
        self._actuator_of = [next(k for k, a in enumerate(actuators)
                                  if a.input_start() <= j < a.input_start() + a.num_inputs())
                             for j in range(len(self.effort))]
        self._port = plant.get_actuation_input_port()
        self._forces = plant.get_applied_generalized_force_input_port()
        self._watch_actuation = self._watch_forces = False
        # The actuation is read every `_u_interval` of simulated time, not every step: reading
        # it re-evaluates the controller, which the next step would otherwise do once.
        self._u_interval = min(1e-3, duration / 1000.0)
        self.t_start = self.t_last = self._t_window = self._t_u = 0.0
        self._steps, self._wall_start, self._wall_end = 0, time.perf_counter(), None

    def start(self, root_context) -> None:
        """Resets the counters at the run's first time.

        Args:
            root_context: The root Context the run starts from.
        """
        plant_context = self.plant.GetMyContextFromRoot(root_context)
        self._watch_actuation = self.effort.size > 0 and self._port.HasValue(plant_context)
        self._watch_forces = self._forces.HasValue(plant_context)
        self.t_start = self.t_last = self._t_window = self._t_u = root_context.get_time()
        self._steps = 0
        self._wall_start = time.perf_counter()
        budget, deadline = self.limits.max_wall_time, self.limits.deadline
        ends = ([] if budget is None else [self._wall_start + budget]) + \
            ([] if deadline is None else [deadline])
        self._wall_end = min(ends, default=None)
        self.saturated_time[:] = 0.0
        self._saturated = [0.0] * len(self._efforts)
        self.failure.clear()

    def saturation(self) -> dict:
        """``{actuator name: fraction of the run its command was at or beyond its effort limit}``."""
        span = self.t_last - self.t_start
        self.saturated_time[:] = self._saturated
        out = {}
        for j, name in enumerate(self._actuator_of):
            actuator = self.actuator_names[name]
            frac = float(self.saturated_time[j] / span) if span > 0 else 0.0
            out[actuator] = max(out.get(actuator, 0.0), frac)
        return out

    def check(self, root_context):
        """The Simulator's monitor: Succeeded, or Failed with :attr:`failure` filled in.

        Args:
            root_context: The root Context after a step.
        """
        limits = self.limits
        t = root_context.get_time()
        self.t_last = t
        plant_context = self.plant.GetMyContextFromRoot(root_context)
        x = self.plant.GetPositionsAndVelocities(plant_context).tolist()
        # float.__ge__(bound, |x|) is False for a NaN: one test for the state and rate limits.
        if not all(map(float.__ge__, self._bounds, map(abs, x))):
            return self._state_failure(t, np.array(x))
        if t - self._t_u >= self._u_interval:
            torque_limit = float(limits.torque_limit)
            if self._watch_forces:
                f = self._forces.Eval(plant_context).tolist()
                if not all(map(torque_limit.__ge__, map(abs, f))):
                    j = next(j for j, fj in enumerate(f) if not abs(fj) <= torque_limit)
                    return self._torque_failure(t, f"{self._forces.get_name()}[{j}]",
                                                "applied generalized force", f[j])
            if self._watch_actuation:
                u = self._port.Eval(plant_context).tolist()
                if not all(map(torque_limit.__ge__, map(abs, u))):
                    j = next(j for j, uj in enumerate(u) if not abs(uj) <= torque_limit)
                    return self._torque_failure(
                        t, f"{self.actuator_names[self._actuator_of[j]]}[{j}]", "actuation", u[j])
                dt, saturated = t - self._t_u, self._saturated
                for j, (uj, effort) in enumerate(zip(u, self._efforts)):
                    if abs(uj) >= effort:
                        saturated[j] += dt
            self._t_u = t
        self._steps += 1
        if self._steps >= limits.collapse_steps:
            average = (t - self._t_window) / self._steps
            if average < self.min_step:
                return self._fail(t, "step collapse", (
                    f"the integration step collapsed: the last {self._steps} steps averaged "
                    f"{average:.3g} s, below the floor min_step = {self.min_step:.3g} s: the run "
                    f"would take {self.duration / average:.2g} steps (an unstable or too stiff loop)"),
                    "step size", average)
            self._steps, self._t_window = 0, t
        if self._wall_end is not None and (now := time.perf_counter()) > self._wall_end:
            wall = now - self._wall_start
            budget = (f"max_wall_time = {limits.max_wall_time:g} s" if self._wall_end != limits.deadline
                      else "the wall-clock budget of its simulation_limits block")
            return self._fail(t, "wall time", (
                f"the run took {wall:.3g} s of wall-clock time, past {budget}, "
                f"at {t - self.t_start:.6g} s of simulated time"), "wall time", wall)
        return EventStatus.Succeeded()

    def _state_failure(self, t, x):
        limits = self.limits
        bad = ~np.isfinite(x) | (np.abs(x) > limits.divergence_limit)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            finite = math.isfinite(x[i])
            why = f"passed the divergence limit {limits.divergence_limit:g}" if finite else "is not finite"
            return self._fail(t, "state limit" if finite else "not finite",
                              f"plant state {self.names[i]} = {x[i]:.6g} {why}", self.names[i], x[i])
        i = self.nq + int(np.flatnonzero(np.abs(x[self.nq:]) > limits.rate_limit)[0])
        return self._fail(t, "rate limit", f"plant velocity {self.names[i]} = {x[i]:.6g} passed "
                          f"the rate limit {limits.rate_limit:g}", self.names[i], x[i])

    def _torque_failure(self, t, name, what, value):
        finite = math.isfinite(value)
        why = f"passed the torque limit {self.limits.torque_limit:g}" if finite else "is not finite"
        return self._fail(t, "torque limit" if finite else "not finite",
                          f"{what} {name} = {value:.6g} {why}", name, value)

    def _fail(self, t, reason, what, signal, value):
        verb = "was stopped" if reason in ("step collapse", "wall time") else "diverged"
        message = f"simulation of '{self.diagram_name}' {verb} at t = {t:.6g} s: {what}"
        self.failure.update(message=message, where=dict(time=t, signal=signal, value=float(value),
                                                        reason=reason))
        return EventStatus.Failed(self.plant, message)
