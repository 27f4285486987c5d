# The package's scenarios: the chapter's loops with plain-valued arguments.
"""The registered scenarios of the chapter's loops.

- ``one_dof``: :func:`~drake_manip.loops.build_one_dof_loop`, PD or unit-mass
  servo on the mass of 7.2-7.4, optionally sampled or delayed;
- ``limit_sampling``, ``limit_delay``, ``limit_resonance``: the three gain
  limits of section 7.4.1 (the unit-mass goal servo sampled every ``period``,
  its force delayed by ``delay``, the flexible joint of torsional
  ``stiffness`` under a rigid design), with their analytic boundaries
  (:mod:`~drake_manip.studies.boundaries`);
- ``computed_torque``, ``independent_pd``: the joint-space loops of 7.6 on the
  two-link, RP or 7-DOF arm, from an initial error on every joint;
- ``osc_7dof``: operational space control (7.83, 7.85) of the 7-DOF arm's
  hand to a goal ``step`` metres away.

The 1-DOF scenarios build their laws from Drake's C++ blocks
(``primitives=True``).
"""

from __future__ import annotations

import math

import numpy as np

from ..control import OperationalSpaceController, OperationalTask
from ..loops import (LoopBuilder, TaskTrajectorySource, build_computed_torque_loop,
                     build_independent_pd_loop, build_one_dof_loop)
from ..robots import FlexibleJointParams, frame_pose, make_plant
from .boundaries import delay_boundary, sampled_boundary
from .scenarios import Parameter, scenario

__all__ = ["IIWA_Q0"]

IIWA_Q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
"""The 7-DOF arm's start (and posture) configuration of ``osc_7dof``."""

UNLIMITED = 1e12  # effort limit of the linear 7.4.1 loops [N or N m]
DIVERGED = dict(divergence_limit=1e3)  # a state 1000 times the unit step: diverged


def _omega(default):
    return Parameter("omega", "rad/s", default, low=1e-3, high=1e4,
                     doc="designed closed-loop frequency (7.27)")


ZETA = Parameter("zeta", "1", 1.0, low=0.0, high=20.0, doc="designed damping ratio (7.28)")


def _set_positions(loop, context, q):
    plant = loop.plant
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), np.asarray(q, dtype=float))


def _one_dof_design(values):
    return values["omega"], values["zeta"]


# ----------------------------------------------------------------------------------------------
# 1-DOF loops
def _prepare_x0(loop, context, values, rng):
    _set_positions(loop, context, [values.get("x0", 0.0)])


@scenario("one_dof", duration=3.0, prepare=_prepare_x0, design=_one_dof_design,
          simulate=DIVERGED,
          parameters=[
              Parameter("controller", "", "servo", choices=("pd", "servo"),
                        doc="physical PD (7.20) or unit-mass servo + model-based portion (7.35)"),
              _omega(10.0), ZETA,
              Parameter("mass", "kg", 1.0, low=1e-6, high=1e6, doc="the plant's mass m"),
              Parameter("mass_scale", "1", 1.0, low=1e-3, high=1e3, doc="m^ / m of the design"),
              Parameter("goal", "m", 1.0, low=-1e3, high=1e3, doc="the goal x_d"),
              Parameter("sampling_period", "s", 0.0, low=0.0, high=10.0,
                        doc="period of a sampled law (0: continuous)"),
              Parameter("delay", "s", 0.0, low=0.0, high=10.0, doc="actuation delay (0: none)"),
              Parameter("effort_limit", "N", 1000.0, low=1e-6, doc="the actuator's force limit"),
              Parameter("x0", "m", 0.0, low=-1e3, high=1e3, structural=False,
                        doc="initial position"),
          ])
def one_dof(controller, omega, zeta, mass, mass_scale, goal, sampling_period, delay, effort_limit):
    """The 1-DOF loop of build_one_dof_loop: PD or servo on a mass, sampled or delayed (7.2-7.4)."""
    return build_one_dof_loop(controller=controller, omega=omega, zeta=zeta, desired=goal,
                              plant_params=dict(mass=mass, effort_limit=effort_limit),
                              mass_estimate=mass_scale * mass,
                              sampling_period=sampling_period or None, delay=delay or None,
                              log_period=1e-3, primitives=True)


def _rule_line(xs, limit_of_x):
    return np.asarray(xs, dtype=float), np.array([limit_of_x(x) for x in xs])


def _span(values, name, default):
    lo, hi = values.get(f"{name}_range", (default / 10, default * 10))
    return np.geomspace(lo, hi, 60)


def _sampling_boundary(x, y, values):
    if {x, y} != {"omega", "period"}:
        return []
    periods = _span(values, "period", 0.02)
    c = sampled_boundary(values["zeta"])
    curves = [("exact boundary (held command)", periods, c / periods),
              ("rule omega_s / 5 = 1 / (5 T)", periods, 1.0 / (5.0 * periods))]
    return [(label, ps, om) if x == "period" else (label, om, ps) for label, ps, om in curves]


@scenario("limit_sampling", duration=2.0, prepare=None, design=_one_dof_design,
          simulate=DIVERGED, boundary=_sampling_boundary,
          parameters=[_omega(10.0), ZETA,
                      Parameter("period", "s", 0.02, low=1e-5, high=10.0,
                                doc="sampling period T of the servo")])
def limit_sampling(omega, zeta, period):
    """The unit-mass goal servo sampled every T, its command held (7.4.1)."""
    return build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, desired=1.0,
                              sampling_period=period, log_period=period / 2,
                              plant_params=dict(effort_limit=UNLIMITED), primitives=True)


def _delay_boundary(x, y, values):
    if {x, y} != {"omega", "delay"}:
        return []
    delays = _span(values, "delay", 0.05)
    c = delay_boundary(values["zeta"])
    curves = [("exact boundary (continuous delay)", delays, c / delays),
              ("rule omega_delay / 3 = 1 / (3 tau)", delays, 1.0 / (3.0 * delays))]
    return [(label, d, om) if x == "delay" else (label, om, d) for label, d, om in curves]


@scenario("limit_delay", duration=3.0, design=_one_dof_design, simulate=DIVERGED,
          boundary=_delay_boundary,
          parameters=[_omega(10.0), ZETA,
                      Parameter("delay", "s", 0.05, low=1e-5, high=10.0,
                                doc="delay tau of the force (20 samples of Drake's DiscreteTimeDelay)")])
def limit_delay(omega, zeta, delay):
    """The unit-mass goal servo with its force delayed by tau (7.4.1)."""
    return build_one_dof_loop(controller="servo", omega=omega, zeta=zeta, desired=1.0,
                              delay=delay, delay_steps=20, log_period=min(delay / 4, 0.01),
                              plant_params=dict(effort_limit=UNLIMITED), primitives=True)


def _resonance_boundary(x, y, values):
    if {x, y} != {"omega", "stiffness"}:
        return []
    k = _span(values, "stiffness", 16.0)
    link = FlexibleJointParams().link_inertia
    om = 0.5 * np.sqrt(k / link)
    return [("rule omega_res / 2 = sqrt(k / I_L) / 2", k, om) if x == "stiffness"
            else ("rule omega_res / 2 = sqrt(k / I_L) / 2", om, k)]


def _link_metrics(loop, result, values):
    link = result["link"]
    return {"link_overshoot": max(0.0, float(np.max(link["theta_L"]) - 1.0)) if link.time.size else math.nan}


@scenario("limit_resonance", duration=4.0, design=_one_dof_design, simulate=DIVERGED,
          boundary=_resonance_boundary, metrics=_link_metrics,
          parameters=[_omega(4.0), ZETA,
                      Parameter("stiffness", "N m/rad", 16.0, low=1e-6, high=1e8,
                                doc="torsional stiffness k of the flexible joint")])
def limit_resonance(omega, zeta, stiffness):
    """The flexible joint under a servo designed on the rigid inertia I_m + I_L (7.4.1)."""
    return build_one_dof_loop(model="flexible_joint", controller="servo", omega=omega, zeta=zeta,
                              desired=1.0, log_period=2e-3, primitives=True,
                              plant_params=dict(stiffness=stiffness, effort_limit=UNLIMITED))


# ----------------------------------------------------------------------------------------------
# Joint-space loops (7.6)
ARMS = ("two_link_arm", "rp_arm", "iiwa14")


def _prepare_joint_error(loop, context, values, rng):
    q_d = loop.plant.GetPositions(loop.plant.CreateDefaultContext())  # the builders' goal
    _set_positions(loop, context, q_d + values["initial_error"])


INITIAL_ERROR = Parameter("initial_error", "rad", 0.1, low=-3.0, high=3.0, structural=False,
                          doc="initial error on every joint (m on a prismatic one)")


@scenario("computed_torque", duration=3.0, prepare=_prepare_joint_error, design=_one_dof_design,
          simulate=DIVERGED,
          parameters=[Parameter("model", "", "two_link_arm", choices=ARMS, doc="the arm"),
                      _omega(10.0), ZETA,
                      Parameter("mass_scale", "1", 1.0, low=1e-3, high=1e3,
                                doc="M^ = mass_scale M, g^ = mass_scale g of the control model (7.65)"),
                      Parameter("include_damping", "", True,
                                doc="the control model knows the joint friction"),
                      INITIAL_ERROR])
def computed_torque(model, omega, zeta, mass_scale, include_damping):
    """Computed torque (7.64, 7.67) on an arm, its control model's masses scaled (7.65)."""
    return build_computed_torque_loop(model, omega=omega, zeta=zeta, mass_scale=mass_scale,
                                      include_damping=include_damping, log_period=1e-3)


@scenario("independent_pd", duration=3.0, prepare=_prepare_joint_error, design=_one_dof_design,
          simulate=DIVERGED,
          parameters=[Parameter("model", "", "two_link_arm", choices=ARMS, doc="the arm"),
                      _omega(5.0), ZETA,
                      Parameter("gravity_compensation", "", False, doc="add g^(q) to the PD"),
                      INITIAL_ERROR])
def independent_pd(model, omega, zeta, gravity_compensation):
    """One PD per joint, gains from each joint's own inertia (7.56, 7.57, 7.59)."""
    return build_independent_pd_loop(model, omega=omega, zeta=zeta, coupling=False,
                                     gravity_compensation=gravity_compensation, log_period=1e-3)


# ----------------------------------------------------------------------------------------------
# Operational space control of the 7-DOF arm
def _prepare_osc(loop, context, values, rng):
    _set_positions(loop, context, IIWA_Q0)


@scenario("osc_7dof", duration=1.5, prepare=_prepare_osc, design=_one_dof_design,
          simulate=DIVERGED,
          parameters=[_omega(25.0), Parameter("zeta", "1", 0.9, low=0.0, high=20.0,
                                              doc="designed damping ratio (7.28)"),
                      Parameter("step", "m", 0.05, low=-0.5, high=0.5,
                                doc="the hand's goal: this far along world y from its start"),
                      Parameter("saturate", "", False,
                                doc="clamp the torques at the arm's effort limits")])
def osc_7dof(omega, zeta, step, saturate):
    """Operational space control of the 7-DOF arm's hand pose to a goal (7.83, 7.85)."""
    loop = LoopBuilder("operational space control, 7-DOF arm")
    plant, _ = make_plant("iiwa14")
    loop.add("plant", plant)
    model, _ = make_plant("iiwa14")
    X0 = frame_pose(model, IIWA_Q0)
    goal = X0.translation() + np.array([0.0, step, 0.0])
    source = loop.add("x_d: goal pose", TaskTrajectorySource(goal, X0.rotation()))
    limits = {} if saturate else dict(torque_limits=None)
    osc = loop.add("operational space controller (7.83, 7.85)",
                   OperationalSpaceController(model, OperationalTask.pose(), omega=omega, zeta=zeta,
                                              posture=IIWA_Q0, posture_omega=6.0, **limits))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.01)
    loop.log("task_error", osc.get_output_port_task_error(),
             [f"e_{a}" for a in osc.task.labels] + [f"edot_{a}" for a in osc.task.labels],
             publish_period=0.01)
    loop.log("tau", osc.get_output_port_generalized_force(), [f"tau{i + 1}" for i in range(7)],
             publish_period=0.01)
    return loop.build(plant)
