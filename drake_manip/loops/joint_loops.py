# The multi-link joint-space closed loops of sections 7.6 (independent PD, computed torque) as named Drake diagrams.
"""Builders of the joint-space diagrams of section 7.6.

Two loops around a multi-link arm from :mod:`drake_manip.robots.models`:

- :func:`build_independent_pd_loop` (Fig 7.17, 7.18): one PD per joint,
  tau = -k_p (q - q_d) - k_v (q' - q'_d) (7.59), gains from each joint's own
  inertia at a nominal configuration (7.56, 7.57), optionally with gravity
  compensation; a :class:`~drake_manip.control.coupling.JointCoupling` block logs the
  disturbance each joint's loop sees (Fig 7.18) and an
  :class:`~drake_manip.control.energy.EnergyMonitor` the energies of 7.6.1.
- :func:`build_computed_torque_loop` (Fig 7.19): the
  :class:`~drake_manip.control.computed_torque.ComputedTorqueController` with a
  control model that may carry wrong masses or no friction (7.65), or any
  controller with the same ports (Drake's ``InverseDynamicsController``).

Logs (named signals of the result): ``state`` (``q1 ... qn``, ``v1 ... vn``),
``desired`` (``q1_d ...``, ``v1_d ...``), ``tau`` (``tau1 ...``), and with the
monitors ``coupling`` (``d1 ...``: the coupling torque of the rest of the
arm), ``loop_disturbance``, one log per coupling term, ``acceleration``
(``a1 ...``) and ``energy`` (K, V_gravity, V_d, total).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from ..control.computed_torque import ComputedTorqueController
from ..control.coupling import COUPLING_TERMS, JointCoupling, independent_joint_gains
from ..control.energy import ENERGY_LABELS, EnergyMonitor
from ..robots.models import make_control_model, make_plant
from ..control.pd import PDController
from .simulation import ControlLoop, LoopBuilder
from .trajectories import DesiredTrajectorySource, set_point
from .wiring import connect_actuation

__all__ = ["build_computed_torque_loop", "build_independent_pd_loop"]


def joint_labels(n: int, prefix: str, suffix: str = "") -> tuple[str, ...]:
    """Column labels ``prefix`` 1 ``suffix``, ..., ``prefix`` n ``suffix``.

    Args:
        n: Number of labels.
        prefix: Text before the joint's number (e.g. "q").
        suffix: Text after it (e.g. "dot").

    Example::

        joint_labels(2, "q", "dot")  # ("q1dot", "q2dot")
    """
    return tuple(f"{prefix}{i + 1}{suffix}" for i in range(n))


def _source(desired, n):
    if isinstance(desired, PiecewisePolynomial):
        if desired.rows() != n or desired.cols() != 1:
            raise ValueError(
                f"desired must be a {n} x 1 PiecewisePolynomial, got {desired.rows()} x {desired.cols()}")
        return DesiredTrajectorySource(desired), "desired trajectory q_d(t)"
    q_d = np.asarray(desired, dtype=float)
    if q_d.shape != (n,) or not np.all(np.isfinite(q_d)):
        raise ValueError(f"desired must be a goal of {n} finite joint positions or a "
                         f"PiecewisePolynomial, got {desired!r}")
    return DesiredTrajectorySource(set_point(q_d)), "goal q_d"


def _loop_start(name, plant, desired, log_period):
    n = plant.num_positions()
    loop = LoopBuilder(name)
    loop.add("plant", plant)
    source, source_name = _source(desired, n)
    loop.add(source_name, source)
    loop.log("state", plant.get_state_output_port(),
             joint_labels(n, "q") + joint_labels(n, "v"), publish_period=log_period)
    loop.log("desired", source.get_output_port_desired_state(),
             joint_labels(n, "q", "_d") + joint_labels(n, "v", "_d"), publish_period=log_period)
    return loop, source


def build_independent_pd_loop(
    model: str = "two_link_arm",
    *,
    plant_params: Mapping | None = None,
    omega=5.0,
    zeta=1.0,
    nominal_positions=None,
    desired=None,
    gravity_compensation: bool = False,
    coupling: bool = True,
    energy: bool = False,
    log_period: float | None = 1e-3,
    name: str = "independent joint PD",
) -> ControlLoop:
    """Independent PD per joint (Fig 7.17), with the coupling and energy monitors.

    Gains k_p,i = m_ii(q_0) omega_i^2, k_v,i = 2 m_ii(q_0) zeta_i omega_i
    (7.56, 7.57 with 7.25, 7.26); q_0 is ``nominal_positions`` (default: the
    model's default configuration).

    Args:
        model: A model of :mod:`drake_manip.robots.models` with nq = nv.
        plant_params: Overrides of the model's parameters.
        omega: Designed closed-loop frequency per joint [rad/s].
        zeta: Designed damping ratio per joint.
        nominal_positions: q_0 of the design.
        desired: A goal q_d or a ``PiecewisePolynomial`` q_d(t) (default: q_0).
        gravity_compensation: Add g^(q) of the (true) model to the PD.
        coupling: Log the :class:`~drake_manip.control.coupling.JointCoupling` terms.
        energy: Log the :class:`~drake_manip.control.energy.EnergyMonitor` energies
            (meaningful for a fixed goal).
        log_period: Log sample period [s] (None: every step).
        name: The Diagram's name.

    Returns:
        The ControlLoop; ``info`` holds ``kp``, ``kv``, ``nominal_inertias``,
        ``nominal_positions``, ``params`` and the ``desired`` source.
    """
    plant, loaded = make_plant(model, **dict(plant_params or {}))
    model_plant, _ = make_plant(model, **dict(plant_params or {}))
    n = plant.num_positions()
    q0 = (plant.GetPositions(plant.CreateDefaultContext()) if nominal_positions is None
          else np.asarray(nominal_positions, dtype=float))
    kp, kv = independent_joint_gains(model_plant, omega=omega, zeta=zeta, positions=q0)
    loop, source = _loop_start(name, plant, q0 if desired is None else desired, log_period)
    pd = loop.add("independent PD (7.59)" if not gravity_compensation else "PD + g^(q)",
                  PDController(kp, kv, control_model=model_plant,
                               gravity_compensation=gravity_compensation))
    loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), pd.get_input_port_desired_state())
    connect_actuation(loop.builder, plant, pd.get_output_port_generalized_force())
    loop.log("tau", pd.get_output_port_generalized_force(), joint_labels(n, "tau"),
             publish_period=log_period)
    monitor = None
    if coupling:
        monitor = loop.add("coupling d = rest of the arm (Fig 7.18)",
                           JointCoupling(make_plant(model, **dict(plant_params or {}))[0],
                                         positions=q0))
        loop.connect(plant.get_state_output_port(), monitor.get_input_port_estimated_state())
        loop.connect(plant.get_generalized_acceleration_output_port(),
                     monitor.get_input_port_generalized_acceleration())
        loop.log("coupling", monitor.get_output_port_coupling_torque(), joint_labels(n, "d"),
                 publish_period=log_period)
        loop.log("loop_disturbance", monitor.get_output_port_loop_disturbance(),
                 joint_labels(n, "d"), publish_period=log_period)
        for term in COUPLING_TERMS:
            loop.log(term, monitor.GetOutputPort(term), joint_labels(n, "d"),
                     publish_period=log_period)
        loop.log("acceleration", plant.get_generalized_acceleration_output_port(),
                 joint_labels(n, "a"), publish_period=log_period)
    if energy:
        meter = loop.add("energy K + V_gravity + V_d",
                         EnergyMonitor(make_plant(model, **dict(plant_params or {}))[0], kp))
        loop.connect(plant.get_state_output_port(), meter.get_input_port_estimated_state())
        loop.connect(source.get_output_port_desired_state(), meter.get_input_port_desired_state())
        loop.log("energy", meter.get_output_port_energy(), ENERGY_LABELS,
                 publish_period=log_period)
    return loop.build(plant, kp=kp, kv=kv, nominal_positions=q0,
                      nominal_inertias=np.diag(model_plant.CalcMassMatrix(
                          _context_at(model_plant, q0))).copy(),
                      params=loaded.params, desired=source, coupling=monitor)


def _context_at(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def build_computed_torque_loop(
    model: str = "two_link_arm",
    *,
    plant_params: Mapping | None = None,
    mass_scale: float = 1.0,
    include_damping: bool = True,
    control_model=None,
    controller=None,
    omega=None,
    zeta=1.0,
    kp=None,
    kv=None,
    ki=None,
    effort_limits=None,
    sampling_period=None,
    desired=None,
    feedforward: bool = True,
    time_step: float = 0.0,
    log_period: float | None = 1e-3,
    name: str = "computed torque",
) -> ControlLoop:
    """Computed-torque control of a model's arm (Fig 7.19).

    Args:
        model: A model of :mod:`drake_manip.robots.models` with nq = nv.
        plant_params: Overrides of the (true) model's parameters.
        mass_scale: Factor on every mass and inertia of the control model (7.65).
        include_damping: False leaves the joint friction out of the control model.
        control_model: A finalized MultibodyPlant to use instead of
            ``make_control_model(model, mass_scale, include_damping)``.
        controller: A system with the ports of Drake's
            ``InverseDynamicsController`` to use instead of a
            :class:`~drake_manip.control.computed_torque.ComputedTorqueController`
            (then the gain arguments are ignored).
        omega, zeta, kp, kv, ki, effort_limits, sampling_period: The
            :class:`~drake_manip.control.computed_torque.ComputedTorqueController`'s.
        desired: A goal q_d or a ``PiecewisePolynomial`` q_d(t) (default: the
            default configuration).
        feedforward: Connect q''_d (7.67).
        time_step: The simulated plant's time step (0: continuous).
        log_period: Log sample period [s] (None: every step).
        name: The Diagram's name.

    Returns:
        The ControlLoop; ``info`` holds the ``controller``, the
        ``control_model``, its parameters (``estimates``), the true
        ``params`` and the ``desired`` source.
    """
    params = dict(plant_params or {})
    plant, loaded = make_plant(model, time_step=time_step, **params)
    estimates = None
    if control_model is None:
        control_model, est = make_control_model(model, mass_scale=mass_scale,
                                                include_damping=include_damping, **params)
        estimates = est.params
    if controller is None:
        controller = ComputedTorqueController(
            control_model, omega=omega, zeta=zeta, kp=kp, kv=kv, ki=ki,
            effort_limits=effort_limits, sampling_period=sampling_period)
    n = plant.num_positions()
    q_default = plant.GetPositions(plant.CreateDefaultContext())
    loop, source = _loop_start(name, plant, q_default if desired is None else desired, log_period)
    ct = loop.add("computed torque (Fig 7.19)", controller)
    loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), ct.get_input_port_desired_state())
    if feedforward:
        loop.connect(source.get_output_port_desired_acceleration(),
                     ct.get_input_port_desired_acceleration())
    connect_actuation(loop.builder, plant, ct.get_output_port_generalized_force())
    loop.log("tau", ct.get_output_port_generalized_force(), joint_labels(n, "tau"),
             publish_period=log_period)
    return loop.build(plant, controller=controller, control_model=control_model,
                      estimates=estimates, params=loaded.params, desired=source)
