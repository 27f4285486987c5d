# The benchmark task: an arm tracking joint sinusoids, and its closed loop for each controller variant.
"""The tracking task every benchmark runs, and the closed loops built for it.

Every variant of a comparison gets the same plant, gains, desired trajectory,
initial state and simulator settings; only the controller block differs:

- the plant is a bare ``MultibodyPlant`` (no SceneGraph, so no geometry and no
  contact: pure rigid-body dynamics, as in roboticstoolbox-python), discrete
  (``time_step`` > 0, e.g. 1 kHz) or continuous;
- the desired trajectory q_d(t) = q_nom + A sin(w t + phi), per joint, with its
  exact derivatives, comes from Drake's C++ ``Sine`` (no Python in the source);
- the gains are k_p = omega^2, k_v = 2 zeta omega on every joint (unit-mass gains);
- the arm starts at rest at q_nom, off the trajectory (e(0) = -A sin phi).

With a perfect control model and a continuous law, computed torque makes every
joint's error obey e'' + k_v e' + k_p e = 0 (7.66), which for zeta = 1 has the closed
form e(t) = (e0 + (e0' + omega e0) t) exp(-omega t): the benchmark's reference
solution (:meth:`TrackingTask.reference_positions`).

Controllers are given as *controller factories*: ``factory(control_plant, task)``
returns a System with input ports named ``estimated_state``, ``desired_state`` and,
optionally, ``desired_acceleration``, and an output port ``generalized_force``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, Multiplexer, Sine

from drake_manip.robots.models import add_model, model_names
from drake_manip.loops.wiring import connect_actuation

__all__ = [
    "ArmSpec",
    "BENT_7DOF",
    "ControllerFactory",
    "Loop",
    "TrackingTask",
    "arm_with_dofs",
    "add_desired_trajectory",
    "build_loop",
    "desired_from_drake",
    "drake_inverse_dynamics",
    "make_arm_plant",
    "two_link_arm",
]

ControllerFactory = Callable[[MultibodyPlant, "TrackingTask"], object]
"""``factory(control_plant, task) -> System`` with the conventional port names."""


@dataclass(frozen=True)
class ArmSpec:
    """Which robot: a model of :mod:`drake_manip.robots.models`, possibly several copies in one plant.

    Args:
        model: A name from :func:`drake_manip.robots.models.model_names`.
        copies: How many copies of it the plant holds (2 for two 7-DOF arms).
    """

    model: str
    copies: int = 1

    @property
    def label(self) -> str:
        return self.model if self.copies == 1 else f"{self.copies} x {self.model}"

    def add_to(self, plant: MultibodyPlant) -> None:
        """Adds the model(s) to an unfinalized plant (copies get the prefixes arm0, arm1, ...)."""
        if self.copies == 1:
            add_model(plant, self.model)
            return
        for i in range(self.copies):
            add_model(plant, self.model, parser=Parser(plant, model_name_prefix=f"arm{i}"))


def two_link_arm() -> ArmSpec:
    """The chapter's two-link arm (Fig 7.16): point masses m1 = 2, m2 = 1 kg, l1 = l2 = 1 m, vertical."""
    return ArmSpec("two_link_arm")


def make_arm_plant(arm: ArmSpec, time_step: float = 0.0, *, gravity: bool = True) -> MultibodyPlant:
    """A finalized bare MultibodyPlant (no SceneGraph) holding ``arm``.

    Args:
        arm: The robot.
        time_step: 0 for a continuous plant, the discrete period otherwise, s.
        gravity: False sets the gravity field to zero (an arm at rest stays at rest).
    """
    plant = MultibodyPlant(time_step=time_step)
    arm.add_to(plant)
    if not gravity:
        plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
    plant.Finalize()
    return plant


def arm_with_dofs(num_dofs: int) -> ArmSpec | None:
    """The first shipped fully actuated model with ``num_dofs`` joints, or None if there is none."""
    for name in model_names():
        try:
            plant = make_arm_plant(ArmSpec(name))
        except Exception:  # a model that cannot be loaded bare is simply not a candidate
            continue
        if (plant.num_positions() == num_dofs == plant.num_velocities()
                and plant.num_actuators() == num_dofs):
            return ArmSpec(name)
    return None


BENT_7DOF = (0.0, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0)
"""q_nom of a 7-joint arm, rad: elbow bent, away from the straight-up singularity."""


def _default_positions(plant: MultibodyPlant) -> np.ndarray:
    return plant.GetPositions(plant.CreateDefaultContext())


@dataclass(frozen=True)
class TrackingTask:
    """Joint-space tracking of q_d(t) = q_nom + A sin(w t + phi) with unit-mass gains.

    Args:
        arm: The robot.
        nominal: q_nom, rad; the arm starts at rest there.
        amplitude: A per joint, rad.
        frequency: w per joint, rad/s.
        phase: phi per joint, rad.
        omega: Closed-loop natural frequency, rad/s (k_p = omega^2, 7.27).
        zeta: Damping ratio (k_v = 2 zeta omega, 7.28).
    """

    arm: ArmSpec
    nominal: np.ndarray
    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray
    omega: float = 10.0
    zeta: float = 1.0

    @classmethod
    def for_arm(cls, arm: ArmSpec, *, nominal=None, omega: float = 10.0,
                zeta: float = 1.0) -> "TrackingTask":
        """The standard task for ``arm``.

        Two-link arm: A = (0.6, 0.9) rad, w = (1.5, 2.5) rad/s, phi = (0.5, 1.0) rad about
        q_nom = 0 (horizontal). Other arms: A = 0.3 rad, w_i = 1 + 0.25 i rad/s,
        phi_i = 0.5 + 0.4 i rad about q_nom: for 7-joint arms (each copy) the bent posture
        :data:`BENT_7DOF`, else the model's default configuration; kept 0.35 rad inside
        finite joint limits.

        Args:
            arm: The robot.
            nominal: q_nom instead of the default above, rad.
            omega, zeta: The servo's design (k_p = omega^2, k_v = 2 zeta omega).
        """
        plant = make_arm_plant(arm)
        n = plant.num_positions()
        if arm == two_link_arm():
            q_nom = np.zeros(2) if nominal is None else np.asarray(nominal, dtype=float)
            return cls(arm, q_nom, np.array([0.6, 0.9]), np.array([1.5, 2.5]),
                       np.array([0.5, 1.0]), omega, zeta)
        i = np.arange(n) % 7
        if nominal is not None:
            q_nom = np.asarray(nominal, dtype=float)
        elif n == 7 * arm.copies:
            q_nom = np.tile(BENT_7DOF, arm.copies)
        else:
            q_nom = _default_positions(plant)
        lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
        q_nom = np.where(np.isfinite(lower) & np.isfinite(upper),
                         np.clip(q_nom, lower + 0.35, upper - 0.35), q_nom)
        return cls(arm, q_nom, np.full(n, 0.3), 1.0 + 0.25 * i, 0.5 + 0.4 * i, omega, zeta)

    @property
    def num_dofs(self) -> int:
        return int(self.nominal.size)

    @property
    def kp(self) -> np.ndarray:
        return np.full(self.num_dofs, self.omega**2)

    @property
    def kv(self) -> np.ndarray:
        return np.full(self.num_dofs, 2.0 * self.zeta * self.omega)

    def desired(self, t):
        """(q_d, q_d', q_d'') at time(s) ``t``; arrays of shape (n,) or (len(t), n)."""
        t = np.asarray(t, dtype=float)[..., None]
        arg = self.frequency * t + self.phase
        q = self.nominal + self.amplitude * np.sin(arg)
        v = self.amplitude * self.frequency * np.cos(arg)
        a = -self.amplitude * self.frequency**2 * np.sin(arg)
        return q, v, a

    def initial_error(self):
        """(e(0), e'(0)) with e = q - q_d, the arm at rest at q_nom."""
        q0, v0, _ = self.desired(0.0)
        return self.nominal - q0, -v0

    def reference_positions(self, t) -> np.ndarray:
        """q(t) under exact continuous computed torque: q_d(t) + e(t), e from (7.66) in closed form.

        Raises:
            ValueError: zeta is not 1 (the closed form used is the critically damped one).
        """
        if self.zeta != 1.0:
            raise ValueError(f"reference_positions needs zeta = 1, got {self.zeta!r}")
        t = np.asarray(t, dtype=float)[..., None]
        e0, de0 = self.initial_error()
        e = (e0 + (de0 + self.omega * e0) * t) * np.exp(-self.omega * t)
        return self.desired(t[..., 0])[0] + e


def add_desired_trajectory(builder: DiagramBuilder, task: TrackingTask):
    """Adds the C++ source of q_d, q_d', q_d''; returns (desired_state, desired_acceleration) ports."""
    n = task.num_dofs
    sine = builder.AddNamedSystem(
        "desired sinusoid", Sine(task.amplitude, task.frequency, task.phase, True))
    offset = builder.AddNamedSystem("q_nom", ConstantVectorSource(task.nominal))
    q_d = builder.AddNamedSystem("q_d", Adder(2, n))
    state = builder.AddNamedSystem("desired_state", Multiplexer([n, n]))
    builder.Connect(sine.GetOutputPort("y0"), q_d.GetInputPort("u0"))
    builder.Connect(offset.get_output_port(), q_d.GetInputPort("u1"))
    builder.Connect(q_d.get_output_port(), state.GetInputPort("u0"))
    builder.Connect(sine.GetOutputPort("y1"), state.GetInputPort("u1"))
    return state.get_output_port(), sine.GetOutputPort("y2")


def desired_from_drake(task: TrackingTask, times):
    """(q_d, q_d', q_d'') evaluated by the Drake trajectory source at ``times``; (len(times), n) each."""
    builder = DiagramBuilder()
    state, acceleration = add_desired_trajectory(builder, task)
    builder.ExportOutput(state, "desired_state")
    builder.ExportOutput(acceleration, "desired_acceleration")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    n = task.num_dofs
    qs, vs, accs = [], [], []
    for t in np.asarray(times, dtype=float):
        context.SetTime(float(t))
        x = diagram.GetOutputPort("desired_state").Eval(context)
        qs.append(x[:n])
        vs.append(x[n:])
        accs.append(diagram.GetOutputPort("desired_acceleration").Eval(context))
    return np.array(qs), np.array(vs), np.array(accs)


def drake_inverse_dynamics(control_plant: MultibodyPlant, task: TrackingTask):
    """Drake's C++ ``InverseDynamicsController`` with the task's gains (k_i = 0)."""
    return InverseDynamicsController(control_plant, task.kp, np.zeros(task.num_dofs), task.kv, True)


@dataclass
class Loop:
    """A built closed (or open) loop of one variant, ready to be simulated repeatedly."""

    name: str
    diagram: object
    plant: MultibodyPlant
    task: TrackingTask
    controller: object | None
    config: SimulatorConfig = field(default_factory=SimulatorConfig)
    control_plant: MultibodyPlant | None = None  # kept alive: Drake's controllers do not own it
    last_stats: dict = field(default_factory=dict)  # steps and derivative evaluations of the last run

    @property
    def time_step(self) -> float:
        return self.plant.time_step()

    def new_context(self):
        """A default context with the arm at rest at the task's q_nom."""
        context = self.diagram.CreateDefaultContext()
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        self.plant.SetPositions(plant_context, self.task.nominal)
        return context

    def simulator(self, config: SimulatorConfig | None = None) -> Simulator:
        simulator = Simulator(self.diagram, self.new_context())
        ApplySimulatorConfig(config or self.config, simulator)
        return simulator

    def run(self, duration: float, config: SimulatorConfig | None = None):
        """Simulates ``duration`` s from the initial state; returns (wall s, CPU s, simulator)."""
        simulator = self.simulator(config)
        wall, cpu = time.perf_counter(), time.process_time()
        simulator.Initialize()
        simulator.AdvanceTo(duration)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        self._record(simulator)
        return wall, cpu, simulator

    def positions(self, simulator) -> np.ndarray:
        context = self.plant.GetMyContextFromRoot(simulator.get_context())
        return self.plant.GetPositions(context)

    def sampled_run(self, times, config: SimulatorConfig | None = None):
        """One run stopping at the increasing ``times``; returns (wall s, CPU s, positions (len, n))."""
        simulator = self.simulator(config)
        out = []
        wall, cpu = time.perf_counter(), time.process_time()
        simulator.Initialize()
        for t in times:
            if t > 0.0:
                simulator.AdvanceTo(float(t))
            out.append(self.positions(simulator))
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        self._record(simulator)
        return wall, cpu, np.array(out)

    def _record(self, simulator):
        integrator = simulator.get_integrator()
        self.last_stats = {"steps": simulator.get_num_steps_taken(),
                           "derivative_evaluations": integrator.get_num_derivative_evaluations()}


def build_loop(task: TrackingTask, controller: ControllerFactory | None, *, time_step: float,
               name: str, config: SimulatorConfig | None = None, gravity: bool = True) -> Loop:
    """Builds the loop of one variant.

    Args:
        task: The tracking task.
        controller: A controller factory, or None for the open-loop floor (zero torque).
        time_step: The plant's period, s (0: continuous).
        name: The variant's name.
        config: Simulator settings (default: Drake's ``SimulatorConfig()``).
        gravity: False for a plant without gravity (the open loop at rest).
    """
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", make_arm_plant(task.arm, time_step, gravity=gravity))
    system = control_plant = None
    if controller is None:
        zero = builder.AddNamedSystem("zero torque", ConstantVectorSource(np.zeros(plant.num_actuators())))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    else:
        control_plant = make_arm_plant(task.arm, 0.0)
        system = builder.AddNamedSystem("controller", controller(control_plant, task))
        desired_state, desired_acceleration = add_desired_trajectory(builder, task)
        builder.Connect(plant.get_state_output_port(), system.GetInputPort("estimated_state"))
        if system.HasInputPort("desired_state"):
            builder.Connect(desired_state, system.GetInputPort("desired_state"))
        if system.HasInputPort("desired_acceleration"):
            builder.Connect(desired_acceleration, system.GetInputPort("desired_acceleration"))
        connect_actuation(builder, plant, system.GetOutputPort("generalized_force"))
    diagram = builder.Build()
    diagram.set_name(name)
    return Loop(name, diagram, plant, task, system, config or SimulatorConfig(), control_plant)
