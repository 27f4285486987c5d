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

Both take the options of :func:`~drake_manip.loops.one_dof.build_one_dof_loop`
that a joint-space loop has: ``disturbance`` (:mod:`~drake_manip.robots.disturbance`
components, summed into the plant's ``applied_generalized_force``),
``sampling_period`` of the controller, ``delay`` and ``delay_steps`` of the
torque on its way to the actuators, and ``log_period``.

Logs (named signals of the result): ``state`` (``q1 ... qn``, ``v1 ... vn``),
``desired`` (``q1_d ...``, ``v1_d ...``), ``tau`` (``tau1 ...``, the
controller's output before any delay), ``disturbance`` (``tau1_dist ...``) when
there is one, and with the
monitors ``coupling`` (``d1 ...``: the coupling torque of the rest of the
arm), ``loop_disturbance``, one log per coupling term, ``acceleration``
(``a1 ...``) and ``energy`` (K, V_gravity, V_d, total).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from pydrake.systems.primitives import DiscreteTimeDelay
from pydrake.trajectories import PiecewisePolynomial

from .._checks import as_gain_vector, check_sampling_period
from ..control.computed_torque import ComputedTorqueController
from ..control.coupling import COUPLING_TERMS, JointCoupling, independent_joint_gains
from ..control.energy import ENERGY_LABELS, EnergyMonitor
from ..robots.disturbance import DisturbanceSource
from ..robots.models import make_control_model, make_plant
from ..control.pd import PDController
from .simulation import ControlLoop, LoopBuilder, check_delay, check_log_period
from .trajectories import DesiredTrajectorySource, set_point
from .wiring import connect_actuation, connect_applied_forces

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


def _check_timing(sampling_period, delay, delay_steps, log_period):
    period = check_sampling_period(sampling_period)
    delay, delay_steps = check_delay(delay, delay_steps)
    return period, delay, delay_steps, check_log_period(log_period)


def _add_disturbance(loop, plant, disturbance, log_period):
    """Sums ``disturbance``'s components into the plant's applied generalized force."""
    if not disturbance:
        return None
    n = plant.num_velocities()
    dist = loop.add("disturbance tau_dist", DisturbanceSource(n, *disturbance))
    connect_applied_forces(loop.builder, plant, [dist.get_output_port_generalized_force()])
    loop.log("disturbance", dist.get_output_port_generalized_force(),
             joint_labels(n, "tau", "_dist"), publish_period=log_period)
    return dist


def _connect_torque(loop, plant, torque, delay, delay_steps, log_period):
    """Logs the controller's torque, delays it when asked, and drives the plant's actuation."""
    n = torque.size()
    loop.log("tau", torque, joint_labels(n, "tau"), publish_period=log_period)
    if delay is not None:
        line = loop.add("time delay", DiscreteTimeDelay(delay / delay_steps, delay_steps, n))
        loop.connect(torque, line.get_input_port())
        torque = line.get_output_port()
    connect_actuation(loop.builder, plant, torque)


def _independent_gains(model_plant, q0, omega, zeta, kp, kv):
    if kp is None and kv is None:
        return independent_joint_gains(model_plant, omega=5.0 if omega is None else omega,
                                       zeta=zeta, positions=q0)
    if omega is not None:
        raise ValueError("give either omega (and zeta) or physical kp and kv, not both")
    if kp is None or kv is None:
        raise ValueError("give both physical kp and kv (or omega and zeta), got only "
                         + ("kp" if kv is None else "kv"))
    n = model_plant.num_velocities()
    return (as_gain_vector("kp", kp, n, unit="N m/rad"),
            as_gain_vector("kv", kv, n, unit="N m s/rad"))


def build_independent_pd_loop(
    model: str = "two_link_arm",
    *,
    plant_params: Mapping | None = None,
    omega=None,
    zeta=1.0,
    kp=None,
    kv=None,
    ki=None,
    integral_limit=None,
    nominal_positions=None,
    desired=None,
    gravity_compensation: bool = False,
    disturbance: Sequence = (),
    sampling_period: float | None = None,
    delay: float | None = None,
    delay_steps: int = 20,
    coupling: bool = True,
    energy: bool = False,
    log_period: float | None = 1e-3,
    name: str = "independent joint PD",
) -> ControlLoop:
    """Independent PD or PID per joint (Fig 7.17), with the coupling and energy monitors.

    tau = -k_p (q - q_d) - k_v (q' - q'_d) - k_i integral of (q - q_d) dt
    [+ g^(q)] (7.59, 7.43).  The physical gains are either given (``kp``,
    ``kv`` per joint) or designed, k_p,i = m_ii(q_0) omega_i^2,
    k_v,i = 2 m_ii(q_0) zeta_i omega_i (7.56, 7.57 with 7.25, 7.26; omega
    = 5 rad/s when neither form is given); q_0 is ``nominal_positions``
    (default: the model's default configuration).  ``ki`` is always
    physical.

    Args:
        model: A model of :mod:`drake_manip.robots.models` with nq = nv.
        plant_params: Overrides of the model's parameters.
        omega: Designed closed-loop frequency per joint [rad/s].
        zeta: Designed damping ratio per joint.
        kp: Physical stiffness per joint [N m/rad], instead of omega.
        kv: Physical damping per joint [N m s/rad], instead of omega.
        ki: Physical integral gain per joint [N m/(rad s)] (default: none, PD).
        integral_limit: Anti-windup bound of the integral per joint [rad s],
            as in :class:`~drake_manip.control.pd.PDController`.
        nominal_positions: q_0 of the design.
        desired: A goal q_d or a ``PiecewisePolynomial`` q_d(t) (default: q_0).
        gravity_compensation: Add g^(q) of the (true) model to the PD.
        disturbance: :mod:`~drake_manip.robots.disturbance` components
            (``Constant``, ``Step``, ``Sinusoid``, ``Noise``) of a joint torque, summed.
        sampling_period: Sample the PD at this period [s] (None: continuous).
        delay: Delay [s] of the torque on its way to the actuators.
        delay_steps: Number of samples N of the delay line (period delay / N).
        coupling: Log the :class:`~drake_manip.control.coupling.JointCoupling` terms.
        energy: Log the :class:`~drake_manip.control.energy.EnergyMonitor` energies
            (meaningful for a fixed goal).
        log_period: Log sample period [s] (None: every step).
        name: The Diagram's name.

    Returns:
        The ControlLoop; ``info`` holds ``kp``, ``kv``, ``ki``, the ``pd``
        controller, ``nominal_inertias``, ``nominal_positions``, ``params``,
        the ``desired`` source and the ``disturbance`` source (or None).

    Raises:
        ValueError: Both omega and kp/kv, only one of kp and kv, a gain of the
            wrong length or sign, a bad sampling period or delay.

    Example::

        from drake_manip import Constant, build_independent_pd_loop
        loop = build_independent_pd_loop(plant_params=dict(plane="horizontal"),
                                         kp=[400.0, 100.0], kv=[40.0, 20.0], ki=[800.0, 200.0],
                                         desired=[0.5, 0.3], disturbance=[Constant([2.0, -1.0])])
        result = loop.simulate(5.0, positions=[0.0, 0.0])
    """
    period, delay, delay_steps, log_period = _check_timing(sampling_period, delay, delay_steps,
                                                           log_period)
    plant, loaded = make_plant(model, **dict(plant_params or {}))
    model_plant, _ = make_plant(model, **dict(plant_params or {}))
    n = plant.num_positions()
    q0 = (plant.GetPositions(plant.CreateDefaultContext()) if nominal_positions is None
          else np.asarray(nominal_positions, dtype=float))
    kp, kv = _independent_gains(model_plant, q0, omega, zeta, kp, kv)
    loop, source = _loop_start(name, plant, q0 if desired is None else desired, log_period)
    law = "PID (7.43)" if ki is not None and np.any(np.asarray(ki) != 0) else "PD (7.59)"
    pd = loop.add(f"independent {law}" if not gravity_compensation else f"{law} + g^(q)",
                  PDController(kp, kv, ki=ki, integral_limit=integral_limit,
                               control_model=model_plant,
                               gravity_compensation=gravity_compensation,
                               sampling_period=period))
    loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), pd.get_input_port_desired_state())
    _connect_torque(loop, plant, pd.get_output_port_generalized_force(), delay, delay_steps,
                    log_period)
    dist = _add_disturbance(loop, plant, disturbance, log_period)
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
    return loop.build(plant, kp=kp, kv=kv, ki=pd.ki, pd=pd, nominal_positions=q0,
                      nominal_inertias=np.diag(model_plant.CalcMassMatrix(
                          _context_at(model_plant, q0))).copy(),
                      params=loaded.params, desired=source, coupling=monitor,
                      disturbance=dist, sampling_period=period, delay=delay,
                      delay_steps=delay_steps if delay else None)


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
    disturbance: Sequence = (),
    delay: float | None = None,
    delay_steps: int = 20,
    time_step: float = 0.0,
    log_period: float | None = 1e-3,
    name: str = "computed torque",
) -> ControlLoop:
    """Computed-torque control of a model's arm (Fig 7.19).

    tau = M^(q) tau' + v^(q, q') + g^(q) (7.64), tau' the unit-mass servo (7.67).
    Under a constant joint disturbance tau_dist and a PD servo the arm rests
    where M^(q) K'_p (q_d - q) = -tau_dist, i.e. q - q_d = (M^ K'_p)^-1 tau_dist.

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
        disturbance: :mod:`~drake_manip.robots.disturbance` components
            (``Constant``, ``Step``, ``Sinusoid``, ``Noise``) of a joint torque, summed.
        delay: Delay [s] of the torque on its way to the actuators.
        delay_steps: Number of samples N of the delay line (period delay / N).
        time_step: The simulated plant's time step (0: continuous).
        log_period: Log sample period [s] (None: every step).
        name: The Diagram's name.

    Returns:
        The ControlLoop; ``info`` holds the ``controller``, the
        ``control_model``, its parameters (``estimates``), the true
        ``params``, the ``desired`` source and the ``disturbance`` source (or None).

    Example::

        from drake_manip import Constant, build_computed_torque_loop
        loop = build_computed_torque_loop(plant_params=dict(plane="horizontal"), omega=10.0,
                                          desired=[0.5, 0.3], disturbance=[Constant([2.0, -1.0])])
        result = loop.simulate(3.0, positions=[0.5, 0.3])
    """
    _, delay, delay_steps, log_period = _check_timing(None, delay, delay_steps, log_period)
    params = dict(plant_params or {})
    plant, loaded = make_plant(model, time_step=time_step, **params)
    estimates = None
    if control_model is None:
        control_model, est = make_control_model(model, mass_scale=mass_scale,
                                                include_damping=include_damping,
                                                time_step=time_step, **params)
        estimates = est.params
    if controller is None:
        controller = ComputedTorqueController(
            control_model, omega=omega, zeta=zeta, kp=kp, kv=kv, ki=ki,
            effort_limits=effort_limits, sampling_period=sampling_period)
    q_default = plant.GetPositions(plant.CreateDefaultContext())
    loop, source = _loop_start(name, plant, q_default if desired is None else desired, log_period)
    ct = loop.add("computed torque (Fig 7.19)", controller)
    loop.connect(plant.get_state_output_port(), ct.get_input_port_estimated_state())
    loop.connect(source.get_output_port_desired_state(), ct.get_input_port_desired_state())
    if feedforward:
        loop.connect(source.get_output_port_desired_acceleration(),
                     ct.get_input_port_desired_acceleration())
    _connect_torque(loop, plant, ct.get_output_port_generalized_force(), delay, delay_steps,
                    log_period)
    dist = _add_disturbance(loop, plant, disturbance, log_period)
    return loop.build(plant, controller=controller, control_model=control_model,
                      estimates=estimates, params=loaded.params, desired=source,
                      disturbance=dist, delay=delay, delay_steps=delay_steps if delay else None)
