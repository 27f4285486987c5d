# Building, simulating and logging a closed loop; divergence stops the run with a message.
"""Closed-loop simulation with named logs.

:class:`LoopBuilder` wraps a ``DiagramBuilder``: it adds named systems and
named ``VectorLogSink`` logs, and builds a :class:`ControlLoop`.  A
ControlLoop simulates with Drake's ``Simulator`` and returns a
:class:`SimulationResult` of named time series, which save to ``.npz`` and
``.csv``.  A run whose state leaves the finite range, or passes a
divergence limit, stops with :class:`SimulationDiverged`, whose message says
when and which signal, and which keeps what was logged until then.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import GetIntegrationSchemes, ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput

from .._checks import check_positive

# Drake's schemes without an error estimate: they always run at the maximum step.
_FIXED_STEP_SCHEMES = ("explicit_euler", "runge_kutta2", "semi_explicit_euler")

__all__ = ["ControlLoop", "LoopBuilder", "Signal", "SimulationDiverged", "SimulationResult"]


@dataclass(frozen=True)
class Signal:
    """One logged signal: sample times and values, one column per label.

    Args:
        time: Sample times [s], shape (num_samples,).
        values: Samples, shape (num_samples, num_columns).
        labels: One name per column.
    """

    time: np.ndarray
    values: np.ndarray  # shape (num_samples, num_columns)
    labels: tuple[str, ...]

    def __getitem__(self, label: str) -> np.ndarray:
        """The column named ``label`` (e.g. ``"x_x"`` or ``"q[0]"``)."""
        try:
            return self.values[:, self.labels.index(label)]
        except ValueError:
            raise KeyError(f"no column {label!r}; the columns are {list(self.labels)}") from None

    def at(self, t) -> np.ndarray:
        """Values linearly interpolated at time(s) ``t``."""
        t = np.asarray(t, dtype=float)
        cols = [np.interp(t, self.time, self.values[:, j]) for j in range(self.values.shape[1])]
        return np.stack(cols, axis=-1)

    @property
    def final(self) -> np.ndarray:
        """The last sample (a copy)."""
        return self.values[-1].copy()

    def plot(self, columns=None, *, ax=None, units=None, ylabel=None, name=None):
        """Draws columns against time on ``ax``, labelled with their units; returns ``ax``.

        Args:
            columns: Column labels to draw (default: all).
            ax: A matplotlib Axes (default: a new pyplot figure's).
            units: One unit for every column (``"m"``) or ``{label: unit}``.
            ylabel: The y axis' label (default: the signal's name and the unit
                when all columns share one).
            name: The signal's name, for the default y label.

        Example::

            result["state"].plot(["x"], units={"x": "m"})
        """
        if ax is None:
            import matplotlib.pyplot as plt

            ax = plt.subplots()[1]
        columns = list(self.labels) if columns is None else [columns] if isinstance(columns, str) \
            else list(columns)
        unit_of = _units(units, columns)
        for label in columns:
            unit = unit_of.get(label)
            ax.plot(self.time, self[label], label=f"{label} [{unit}]" if unit else label)
        shared = {unit_of.get(label) for label in columns}
        unit = shared.pop() if len(shared) == 1 else None
        if ylabel is None:
            ylabel = " ".join(filter(None, [name or ", ".join(columns), f"[{unit}]" if unit else None]))
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if len(columns) > 1 or not ylabel.startswith(columns[0]):
            ax.legend(fontsize=8)
        return ax


@dataclass
class SimulationResult:
    """Named signals of one simulation run.

    Args:
        signals: ``{name: Signal}``, as :meth:`LoopBuilder.log` named them.
        final_time: The time the run ended at [s].

    Example::

        result = loop.simulate(2.0, positions=[0.0])
        result["state"]["x"]          # one column of one signal
        result.save_npz("out/run")    # and SimulationResult.load_npz("out/run.npz")
    """

    signals: dict[str, Signal] = field(default_factory=dict)
    final_time: float = 0.0

    def __getitem__(self, name: str) -> Signal:
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"no signal {name!r}; logged are {sorted(self.signals)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.signals

    @property
    def names(self) -> list[str]:
        """The signals' names."""
        return list(self.signals)

    def plot(self, names=None, *, fig=None, units=None):
        """Draws each named signal on its own axes, one under the other; returns the Figure.

        Args:
            names: Signal names to draw (default: all).
            fig: A matplotlib Figure (default: a new pyplot figure).
            units: ``{signal name: units}``, each as :meth:`Signal.plot` takes them.

        Example::

            result.plot(["state", "force"], units={"state": {"x": "m", "xdot": "m/s"},
                                                   "force": "N"})
        """
        names = self.names if names is None else [names] if isinstance(names, str) else list(names)
        for name in names:
            self[name]  # an unknown name is a KeyError naming the logged ones
        if fig is None:
            import matplotlib.pyplot as plt

            fig = plt.figure(figsize=(7, 2.5 * len(names)))
        axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
        for ax, name in zip(axes, names):
            self[name].plot(ax=ax, units=(units or {}).get(name), name=name)
        return fig

    def save_npz(self, path) -> Path:
        """Saves every signal as ``<name>/time``, ``<name>/values``, ``<name>/labels``.

        The run's ``final_time`` is saved as ``final_time``.  Like numpy, a
        ``.npz`` suffix is appended when ``path`` has none.

        Returns:
            The path of the written file.
        """
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {"final_time": np.array(float(self.final_time))}
        for name, s in self.signals.items():
            arrays[f"{name}/time"] = s.time
            arrays[f"{name}/values"] = s.values
            arrays[f"{name}/labels"] = np.array(s.labels)
        np.savez_compressed(path, **arrays)
        return path

    @classmethod
    def load_npz(cls, path) -> "SimulationResult":
        """Reads a file written by :meth:`save_npz`."""
        with np.load(path) as data:
            # Signal arrays are "<name>/<field>"; keys without "/" are run data.
            names = sorted({k.rsplit("/", 1)[0] for k in data.files if "/" in k})
            signals = {n: Signal(data[f"{n}/time"], data[f"{n}/values"],
                                 tuple(str(x) for x in data[f"{n}/labels"])) for n in names}
            if "final_time" in data.files:
                final = float(data["final_time"])
            else:
                final = max((s.time[-1] for s in signals.values() if s.time.size), default=0.0)
        return cls(signals, float(final))

    def save_csv(self, directory) -> list[Path]:
        """Writes one ``<name>.csv`` per signal (a ``time`` column, then the labels)."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        paths = []
        for name, s in self.signals.items():
            p = directory / f"{name}.csv"
            p.parent.mkdir(parents=True, exist_ok=True)  # a name "a/b" writes a/b.csv
            with p.open("w", newline="") as f:
                w = csv.writer(f)
                w.writerow(("time",) + s.labels)
                for t, row in zip(s.time, s.values):
                    w.writerow([repr(float(t))] + [repr(float(v)) for v in row])
            paths.append(p)
        return paths


def _units(units, columns) -> dict:
    """``{column: unit}`` from one unit for all columns, a mapping, or None."""
    if units is None:
        return {}
    if isinstance(units, str):
        return {label: units for label in columns}
    if not hasattr(units, "get"):
        raise TypeError(f"units must be a string, a mapping or None, got {type(units).__name__}")
    return dict(units)


class SimulationDiverged(RuntimeError):
    """A simulation left the finite range or passed its divergence limit.

    Args:
        message: What diverged, when (the exception's text).
        time: Simulation time [s] at which the divergence was detected.
        signal: Name of the offending signal.
        value: Its value then.
        result: The :class:`SimulationResult` logged up to that time.
    """

    def __init__(self, message, *, time, signal, value, result):
        super().__init__(message)
        self.time, self.signal, self.value, self.result = time, signal, value, result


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
        """Connects output port ``src`` to input port ``dst``."""
        self.builder.Connect(src, dst)

    def log(self, name: str, port, labels=None, *, publish_period: float | None = None):
        """Logs an output port under ``name``.

        Args:
            name: Signal name in the result (also the logger's system name).
            port: A vector-valued output port.
            labels: Column names (default: ``<port>[i]``).
            publish_period: Sample period [s]; None logs every simulator step.
        """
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
            sink = LogVectorOutput(port, self.builder, check_positive("publish_period", publish_period))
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
                 divergence_limit: float = 1e6, monitor: bool = True) -> SimulationResult:
        """Simulates for ``duration`` seconds and returns the logs.

        Args:
            duration: Simulated time [s].
            positions, velocities: Initial plant state (default: the plant's default).
            context: A prepared root Context instead (e.g. with controller state set).
            integrator: Drake integrator scheme ("runge_kutta3", "runge_kutta5",
                "implicit_euler", ...), used for continuous state.
            accuracy: Target accuracy of error-controlled integrators.
            max_step: Largest integration step [s] (default: min(0.1 s, duration / 50)).
            fixed_step: Run the integrator at ``max_step`` without error control.
            divergence_limit: A plant state whose magnitude passes this, or a
                non-finite one, stops the run.
            monitor: Watch for divergence (a small per-step cost).

        Raises:
            SimulationDiverged: The state left the finite range or passed the limit.
            ValueError: A non-positive duration, accuracy, max_step or
                divergence_limit, an unknown integrator, or positions or
                velocities of the wrong length or not finite.
        """
        duration = check_positive("duration", duration)
        schemes = GetIntegrationSchemes()
        if integrator not in schemes:
            raise ValueError(f"integrator must be one of {schemes}, got {integrator!r}")
        check_positive("accuracy", accuracy)
        check_positive("divergence_limit", divergence_limit)
        if context is None:
            context = self.create_context(positions=positions, velocities=velocities)
        elif positions is not None or velocities is not None:
            raise ValueError("give either context or positions/velocities, not both")
        for sink, _ in self.logs.values():
            sink.FindMutableLog(context).Clear()
        simulator = Simulator(self.diagram, context)
        if max_step is not None:
            check_positive("max_step", max_step)
        step = max_step if max_step is not None else 0.1
        ResetIntegratorFromFlags(simulator, integrator, step)
        sim_integrator = simulator.get_mutable_integrator()
        if integrator not in _FIXED_STEP_SCHEMES:
            sim_integrator.set_target_accuracy(accuracy)
            sim_integrator.set_fixed_step_mode(bool(fixed_step))
        if max_step is None:
            sim_integrator.set_maximum_step_size(min(0.1, duration / 50.0))
        failure = {}
        if monitor:
            simulator.set_monitor(self._monitor(divergence_limit, failure))
        start = context.get_time()
        try:
            simulator.Initialize()
            simulator.AdvanceTo(start + duration)
        except RuntimeError as err:
            result = self._collect(context)
            if failure:
                raise SimulationDiverged(failure["message"], result=result, **failure["where"]) from None
            t = context.get_time()
            state, signal, value = self._describe_state(context)
            raise SimulationDiverged(
                f"simulation of '{self.diagram.get_name()}' failed at t = {t:.6g} s "
                f"with plant state {state}: {err}",
                time=t, signal=signal, value=value, result=result) from err
        return self._collect(context)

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

    def _monitor(self, limit, failure):
        plant = self.plant
        names = plant.GetStateNames(add_model_instance_prefix=False)

        def check(root_context):
            x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(root_context))
            bad = ~np.isfinite(x) | (np.abs(x) > limit)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                t = root_context.get_time()
                why = "is not finite" if not math.isfinite(x[i]) else f"passed the divergence limit {limit:g}"
                message = (f"simulation of '{self.diagram.get_name()}' diverged at t = {t:.6g} s: "
                           f"plant state {names[i]} = {x[i]:.6g} {why}")
                failure["message"] = message
                failure["where"] = dict(time=t, signal=names[i], value=float(x[i]))
                return EventStatus.Failed(plant, message)
            return EventStatus.Succeeded()

        return check

    def _collect(self, context) -> SimulationResult:
        signals = {}
        for name, (sink, labels) in self.logs.items():
            log = sink.FindLog(context)
            signals[name] = Signal(np.array(log.sample_times(), copy=True),
                                   np.array(log.data(), copy=True).T, labels)
        return SimulationResult(signals, float(context.get_time()))


def _vector(name, value, size):
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.shape != (size,):
        raise ValueError(f"{name} must have length {size}, got shape {arr.shape}")
    # MultibodyPlant aborts the process (not an exception) on a non-finite state.
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr
