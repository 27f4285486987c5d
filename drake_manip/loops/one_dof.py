# The chapter's 1-DOF closed loops (sections 7.2-7.4) as named Drake diagrams.
"""One builder for every 1-DOF diagram of sections 7.2-7.4.

:func:`build_one_dof_loop` wires the chapter's decomposition for a single
axis::

    desired trajectory -> servo f' -> model-based portion f = m^ f' + b^ -> [time delay]
        -> plant (+ friction b(x, x') + disturbance f_dist) -> estimated state -> servo

with a name on every system, so that the Graphviz picture reads like the
chapter's figure.  The parts are optional:

- ``controller=None``: the passive mass-spring-damper of 7.2 (Fig 7.5-7.8);
- ``controller="pd"``: PD in physical units, f = -k_p (x - x_d) - k_v (x' - x'_d)
  (7.20, Fig 7.9, 7.14);
- ``controller="servo"``: the unit-mass servo
  f' = x''_d - k'_v e' - k'_p e [- k'_i int e] (7.35, 7.43) and the model-based
  portion f = alpha f' + beta, alpha = m^, beta = b^(x, x') (7.30-7.32)
  (Fig 7.11-7.13), beta any function of (x, x') (``beta=``, e.g. the plant's own
  spring and damping, ``beta="plant"``);
- ``friction``: a friction b(x') beyond the joint's viscous damping, applied
  to the plant by a :class:`~drake_manip.robots.friction.JointFriction` block (7.29);
- ``disturbance``: f_dist(t) into the plant's applied force (7.38, Fig 7.13);
- ``sampling_period``: a sampled servo (or PD), its command held between
  samples (7.4.1);
- ``delay``: a delay of the force on its way to the actuator, Drake's
  ``DiscreteTimeDelay`` (7.4.1).

The model is ``prismatic_1dof`` (the controlled coordinate is the joint x) or
``flexible_joint`` (the controlled coordinate is the motor angle, read by a
"motor encoder"; the link angle is logged too), built with
:func:`drake_manip.robots.models.make_plant`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from pydrake.systems.primitives import (Adder, ConstantVectorSource, DiscreteTimeDelay, MatrixGain,
                                        Multiplexer, TrajectorySource, ZeroOrderHold)
from pydrake.trajectories import PiecewisePolynomial

from .._checks import check_positive, check_sampling_period
from ..control.compensation import MassFrictionCompensation, as_beta, linear_beta, plant_beta
from ..robots.disturbance import DisturbanceSource
from ..robots.friction import FrictionModel, JointFriction
from ..design.gains import physical_gains
from ..robots.models import make_plant
from ..control.pd import PDController
from ..control.servo import UnitMassServo, servo_gains
from .simulation import ControlLoop, LoopBuilder, check_delay, check_log_period
from .trajectories import DesiredTrajectorySource, set_point
from .wiring import connect_actuation, connect_applied_forces

__all__ = ["CONTROLLERS", "ONE_DOF_MODELS", "build_one_dof_loop", "controlled_inertia"]

ONE_DOF_MODELS = ("prismatic_1dof", "flexible_joint")
"""Models :func:`build_one_dof_loop` accepts."""

CONTROLLERS = (None, "pd", "servo")
"""Controller kinds: passive (None), physical PD, unit-mass servo with model-based portion."""

_DEFAULT_LOG_PERIOD = 1e-3


def controlled_inertia(loaded_model) -> float:
    """The mass (or rigid inertia) the 1-DOF design sees.

    For ``prismatic_1dof`` the moving mass m; for ``flexible_joint`` the total
    rigid inertia I_m + I_L, what a design that ignores the spring uses.

    Args:
        loaded_model: A :class:`~drake_manip.robots.models.LoadedModel`.
    """
    p = loaded_model.params
    if loaded_model.name == "prismatic_1dof":
        return float(p.mass)
    if loaded_model.name == "flexible_joint":
        return float(p.motor_inertia + p.link_inertia)
    raise ValueError(f"model must be one of {ONE_DOF_MODELS}, got {loaded_model.name!r}")


def _desired_source(desired):
    if isinstance(desired, PiecewisePolynomial):
        if desired.rows() != 1 or desired.cols() != 1:
            raise ValueError(
                f"desired must be a 1 x 1 PiecewisePolynomial, got {desired.rows()} x {desired.cols()}")
        return DesiredTrajectorySource(desired), "desired trajectory"
    try:
        x_d = float(desired)
    except (TypeError, ValueError):
        raise ValueError(
            f"desired must be a number (a goal x_d) or a PiecewisePolynomial, got {desired!r}") from None
    if not math.isfinite(x_d):
        raise ValueError(f"desired must be finite, got {desired!r}")
    return DesiredTrajectorySource(set_point(x_d)), "goal x_d"


def build_one_dof_loop(
    *,
    name: str = "1-DOF loop",
    model: str = "prismatic_1dof",
    plant_params: Mapping | None = None,
    friction: FrictionModel | None = None,
    controller: str | None = "servo",
    omega=None,
    zeta=1.0,
    kp=None,
    kv=None,
    ki=None,
    integral_limit=None,
    anti_windup: str = "clamp",
    mass_estimate=None,
    friction_estimate: FrictionModel | None = None,
    beta=None,
    desired=0.0,
    feedforward: bool = True,
    disturbance: Sequence = (),
    sampling_period: float | None = None,
    delay: float | None = None,
    delay_steps: int = 20,
    log_period: float | None = _DEFAULT_LOG_PERIOD,
    primitives: bool = False,
) -> ControlLoop:
    """Builds a 1-DOF closed loop of sections 7.2-7.4 with named systems.

    Systems (their names are what the Graphviz picture shows): ``plant``,
    ``goal x_d`` or ``desired trajectory``, ``PD controller`` or ``servo`` and
    ``model-based portion``, ``friction b(x, x')``, ``disturbance f_dist``,
    ``applied forces`` (the sum of the two), ``time delay``, and for the
    flexible joint ``motor encoder`` and ``link angle``.

    Logs (see :class:`~drake_manip.loops.simulation.SimulationResult`): ``state``
    (columns ``x``, ``xdot`` of the controlled coordinate), ``link``
    (``theta_L``, ``theta_L_dot``, flexible joint only), and with a controller
    ``desired`` (``x_d``, ``xdot_d``), ``force`` (``f``), ``commanded_acceleration``
    (``f_prime``, servo only) and ``disturbance`` (``f_dist``) when there is one.

    Gains: for ``"servo"`` the unit-mass gains k'_p, k'_v, k'_i, given as
    ``kp``/``kv``/``ki`` or designed from ``omega``, ``zeta`` (7.27, 7.28);
    for ``"pd"`` the physical gains k_p, k_v, given or designed on the mass
    estimate m^ as k_p = m^ omega^2, k_v = 2 m^ zeta omega (7.25, 7.26).
    ``loop.info`` holds both forms (``kp``, ``kv``, ``ki`` physical,
    ``kp_prime``, ``kv_prime``, ``ki_prime`` unit-mass), the true and estimated
    mass (``mass``, ``mass_estimate``) and the desired trajectory.

    Args:
        name: The Diagram's name.
        model: ``"prismatic_1dof"`` or ``"flexible_joint"``.
        plant_params: Overrides of the model's parameters (e.g.
            ``{"mass": 2.0, "damping": 4.8, "stiffness": 8.0}``).  MultibodyPlant
            clamps the actuation to the model's ``effort_limit`` (1000 N or N m
            by default); a linear study with large commands raises it.
        friction: Friction b(x') applied to the plant besides its joint damping.
        controller: None (passive), ``"pd"`` or ``"servo"``.
        omega: Desired closed-loop frequency [rad/s].
        zeta: Desired damping ratio (default 1).
        kp, kv: Gains instead of ``omega`` (unit-mass for the servo, physical for PD).
        ki: Unit-mass integral gain k'_i (servo only), the PID law (7.43).
        integral_limit: Anti-windup bound of the servo's integral.
        anti_windup: ``"clamp"`` (default: the integral bounded by
            ``integral_limit`` only) or ``"conditional"``: the servo's integral
            stops while the model-based portion's force is beyond the model's
            ``effort_limit`` and the error would push it further (servo with
            ``ki`` only).
        mass_estimate: m^ (default: the model's mass, or rigid inertia I_m + I_L).
        friction_estimate: A friction estimate b^(x') of the model-based portion
            (default: none).
        beta: Further terms of the model-based portion's beta = b^(x, x') (7.32),
            summed with ``friction_estimate``: a callable ``beta(x, xdot) -> force``,
            a sequence of them (:class:`~drake_manip.control.compensation.SpringTerm`,
            ``ViscousTerm``, ``FrictionTerm``, ``GravityTerm``), or ``"plant"``: the
            ``prismatic_1dof`` model's own spring, damping and Coulomb friction
            (:func:`~drake_manip.control.compensation.plant_beta`).  Servo only.
        desired: A goal x_d (number) or a 1 x 1 ``PiecewisePolynomial`` x_d(t).
        feedforward: Connect the desired acceleration x''_d to the servo (7.35).
        disturbance: :mod:`~drake_manip.robots.disturbance` components, summed.
        sampling_period: Sample the servo (or PD) at this period [s]; the
            model-based portion acts continuously on the held command.
        delay: Delay [s] of the force on its way to the actuator.
        delay_steps: Number of samples N of the delay line: the delay block
            samples the force every delay / N seconds and holds it.
        log_period: Sample period of the logs [s] (None: every simulator step).
        primitives: Build the desired source, the servo (or PD) and the
            model-based portion from Drake's C++ blocks (``ConstantVectorSource``
            or ``TrajectorySource``, ``Multiplexer``, ``MatrixGain``,
            ``ZeroOrderHold`` for a sampled law), so that a simulation step
            costs no Python call; the laws and the logs are the same.  Needs a
            linear law: no ``ki``, ``integral_limit`` or ``friction_estimate``, and a
            ``beta`` of linear terms only (``SpringTerm``, ``ViscousTerm``,
            ``GravityTerm``, friction without a Coulomb level), computed by a
            ``MatrixGain`` as beta = K [x; x'] + c
            (:func:`~drake_manip.control.compensation.linear_beta`).

    Returns:
        The :class:`~drake_manip.loops.simulation.ControlLoop`.

    Raises:
        ValueError: Unknown model or controller, gains for the wrong controller,
            a non-positive mass estimate, delay or sampling period, or with
            ``primitives=True`` a beta that is not linear in (x, x').
    """
    if model not in ONE_DOF_MODELS:
        raise ValueError(f"model must be one of {ONE_DOF_MODELS}, got {model!r}")
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    if friction is not None and not isinstance(friction, FrictionModel):
        raise ValueError(f"friction must be a FrictionModel or None, got {type(friction).__name__}")
    if friction_estimate is not None and not isinstance(friction_estimate, FrictionModel):
        raise ValueError(
            f"friction_estimate must be a FrictionModel or None, got {type(friction_estimate).__name__}")
    period = check_sampling_period(sampling_period)
    delay, delay_steps = check_delay(delay, delay_steps)
    log_period = check_log_period(log_period)
    if controller is None:
        given = [k for k, v in (("omega", omega), ("kp", kp), ("kv", kv), ("ki", ki),
                                ("mass_estimate", mass_estimate),
                                ("friction_estimate", friction_estimate), ("beta", beta),
                                ("sampling_period", period), ("delay", delay)) if v is not None]
        if given:
            raise ValueError(f"a passive loop (controller=None) takes no {', '.join(given)}")
    if controller == "pd" and (ki is not None or integral_limit is not None
                               or friction_estimate is not None or beta is not None):
        raise ValueError("ki, integral_limit, friction_estimate and beta need controller='servo'")
    if primitives and (ki is not None or integral_limit is not None or friction_estimate is not None):
        raise ValueError("primitives=True builds a linear law: it takes no ki, integral_limit "
                         "or friction_estimate (a linear beta goes in beta=)")
    if anti_windup != "clamp" and (controller != "servo" or ki is None or primitives):
        raise ValueError("anti_windup='conditional' needs controller='servo' with ki "
                         "(and primitives=False)")
    if isinstance(beta, str) and beta != "plant":
        raise ValueError(f"beta must be a callable, a sequence of callables or 'plant', got {beta!r}")
    if beta == "plant" and model != "prismatic_1dof":
        raise ValueError(f"beta='plant' needs model='prismatic_1dof', got {model!r}")

    plant, loaded = make_plant(model, **dict(plant_params or {}))
    mass = controlled_inertia(loaded)
    m_hat = mass if mass_estimate is None else check_positive("mass_estimate", mass_estimate)
    if isinstance(beta, str):
        beta = plant_beta(loaded.params)
    if beta is not None:
        as_beta(beta, 1)  # checks it at construction
    linear = None
    if primitives and beta is not None:
        try:
            linear = linear_beta(beta, 1)
        except ValueError as err:
            raise ValueError(f"primitives=True computes beta with MatrixGain blocks: {err}") from None

    lb = LoopBuilder(name)
    lb.add("plant", plant)
    flexible = model == "flexible_joint"
    if flexible:
        # q = [motor, deflection]: the servo reads the motor; the link angle is motor + deflection.
        encoder = lb.add("motor encoder", MatrixGain(np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]])))
        link = lb.add("link angle", MatrixGain(np.array([[1.0, 1.0, 0, 0], [0, 0, 1.0, 1.0]])))
        lb.connect(plant.get_state_output_port(), encoder.get_input_port())
        lb.connect(plant.get_state_output_port(), link.get_input_port())
        state_port = encoder.get_output_port()
        lb.log("link", link.get_output_port(), ("theta_L", "theta_L_dot"), publish_period=log_period)
    else:
        state_port = plant.get_state_output_port()
    lb.log("state", state_port, ("x", "xdot"), publish_period=log_period)

    applied = []
    if friction is not None:
        fr = lb.add("friction b(x, x')", JointFriction(friction, plant.num_positions(),
                                                      plant.num_velocities()))
        lb.connect(plant.get_state_output_port(), fr.get_input_port_estimated_state())
        applied.append(fr.get_output_port_generalized_force())
    dist = None
    if disturbance:
        dist = lb.add("disturbance f_dist", DisturbanceSource(plant.num_velocities(), *disturbance))
        applied.append(dist.get_output_port_generalized_force())
        if not flexible:
            lb.log("disturbance", dist.get_output_port_generalized_force(), ("f_dist",),
                   publish_period=log_period)
    if applied:
        connect_applied_forces(lb.builder, plant, applied)

    info = dict(model=model, params=loaded.params, controller=controller, mass=mass,
                mass_estimate=m_hat, friction=friction, friction_estimate=friction_estimate,
                beta=beta, anti_windup=anti_windup,
                sampling_period=period, delay=delay, delay_steps=delay_steps if delay else None,
                disturbance=dist)
    if controller is None:
        return lb.build(plant, **info)

    if primitives:
        force = _primitive_controller(lb, state_port, info, controller=controller, desired=desired,
                                      omega=omega, zeta=zeta, kp=kp, kv=kv, m_hat=m_hat,
                                      period=period, feedforward=feedforward,
                                      log_period=log_period, beta=linear)
    else:
        source, source_name = _desired_source(desired)
        lb.add(source_name, source)
        lb.log("desired", source.get_output_port_desired_state(), ("x_d", "xdot_d"),
               publish_period=log_period)
        info.update(desired=source)

        if controller == "pd":
            kp_, kv_ = _pd_gains(m_hat, omega, zeta, kp, kv)
            pd = lb.add("PD controller", PDController(kp_, kv_, num_dofs=1, sampling_period=period))
            lb.connect(state_port, pd.get_input_port_estimated_state())
            lb.connect(source.get_output_port_desired_state(), pd.get_input_port_desired_state())
            force = pd.get_output_port_generalized_force()
            info.update(kp=float(kp_), kv=float(kv_), ki=0.0, kp_prime=float(kp_) / m_hat,
                        kv_prime=float(kv_) / m_hat, ki_prime=0.0)
        else:
            conditional = anti_windup == "conditional"
            servo = lb.add("servo", UnitMassServo(
                1, omega=omega, zeta=zeta, kp=kp, kv=kv, ki=ki, integral_limit=integral_limit,
                anti_windup=anti_windup,
                effort_limit=loaded.params.effort_limit if conditional else None,
                sampling_period=period))
            lb.connect(state_port, servo.get_input_port_estimated_state())
            lb.connect(source.get_output_port_desired_state(), servo.get_input_port_desired_state())
            if feedforward:
                lb.connect(source.get_output_port_desired_acceleration(),
                           servo.get_input_port_desired_acceleration())
            comp = lb.add("model-based portion", MassFrictionCompensation(m_hat, friction_estimate,
                                                                            beta=beta))
            lb.connect(state_port, comp.get_input_port_estimated_state())
            lb.connect(servo.get_output_port_commanded_acceleration(),
                       comp.get_input_port_commanded_acceleration())
            lb.log("commanded_acceleration", servo.get_output_port_commanded_acceleration(),
                   ("f_prime",), publish_period=log_period)
            force = comp.get_output_port_generalized_force()
            if conditional:
                lb.connect(force, servo.get_input_port_commanded_force())
            kpp, kvp, kip = (float(g[0]) for g in servo.gains)
            info.update(kp_prime=kpp, kv_prime=kvp, ki_prime=kip, kp=m_hat * kpp, kv=m_hat * kvp,
                        ki=m_hat * kip)
    lb.log("force", force, ("f",), publish_period=log_period)

    if delay is not None:
        line = lb.add("time delay", DiscreteTimeDelay(delay / delay_steps, delay_steps, force.size()))
        lb.connect(force, line.get_input_port())
        force = line.get_output_port()
    if flexible:
        lb.connect(force, plant.get_actuation_input_port())
    else:
        connect_actuation(lb.builder, plant, force)
    return lb.build(plant, **info)


def _pd_gains(m_hat, omega, zeta, kp, kv) -> tuple[float, float]:
    """The physical PD gains: from omega and zeta for the estimated mass m^ (7.25, 7.26), or kp, kv."""
    if omega is not None:
        if kp is not None or kv is not None:
            raise ValueError("give either omega (and zeta) or kp and kv, not both")
        kp_, kv_ = physical_gains(m_hat, omega, zeta)
    else:
        kp_, kv_, _ = servo_gains(1, kp=kp, kv=kv)
    return float(np.ravel(kp_)[0]), float(np.ravel(kv_)[0])


def _primitive_controller(lb, state_port, info, *, controller, desired, omega, zeta, kp, kv, m_hat,
                          period, feedforward, log_period, beta=None):
    """Adds the source and the linear law from Drake's blocks; returns the force port.

    The servo is f' = K [x; x'; x_d; x'_d; x''_d] with K = [-k'_p, -k'_v, k'_p, k'_v, 1]
    (7.35) and the model-based portion f = m^ f' + beta (7.30-7.32), beta = K_b [x; x'] + c
    (``beta = (K_b, c)`` from :func:`~drake_manip.control.compensation.linear_beta`, or None
    for beta = 0); the PD is f = [-k_p, -k_v, k_p, k_v] [x; x'; x_d; x'_d] (7.20).  A sampled
    law holds its output in a ``ZeroOrderHold`` sampled from t = 0.
    """
    if isinstance(desired, PiecewisePolynomial):
        _desired_source(desired)  # checks the shape
        source = lb.add("desired trajectory", TrajectorySource(desired, output_derivative_order=2))
        desired_state = lb.add("desired [x_d; x'_d]", MatrixGain(np.eye(2, 3)))
        lb.connect(source.get_output_port(), desired_state.get_input_port())
        desired_port, reference = source.get_output_port(), 3
    else:
        _desired_source(desired)
        source = lb.add("goal x_d", ConstantVectorSource(np.array([float(desired), 0.0])))
        desired_state = source
        desired_port, reference = source.get_output_port(), 2
    lb.log("desired", desired_state.get_output_port(), ("x_d", "xdot_d"), publish_period=log_period)
    info.update(desired=source)
    mux = lb.add("[x; x'; x_d; x'_d; x''_d]", Multiplexer([2, reference]))
    lb.connect(state_port, mux.get_input_port(0))
    lb.connect(desired_port, mux.get_input_port(1))
    if controller == "pd":
        kp_, kv_ = _pd_gains(m_hat, omega, zeta, kp, kv)
        row = [-kp_, -kv_, kp_, kv_] + ([0.0] if reference == 3 else [])
        law = lb.add("PD controller", MatrixGain(np.array([row])))
        lb.connect(mux.get_output_port(), law.get_input_port())
        out = law.get_output_port()
        if period is not None:
            hold = lb.add("PD sample and hold", ZeroOrderHold(period, 1))
            lb.connect(out, hold.get_input_port())
            out = hold.get_output_port()
        info.update(kp=kp_, kv=kv_, ki=0.0, kp_prime=kp_ / m_hat, kv_prime=kv_ / m_hat, ki_prime=0.0)
        return out
    kpp, kvp, _ = (float(g[0]) for g in servo_gains(1, omega=omega, zeta=zeta, kp=kp, kv=kv))
    row = [-kpp, -kvp, kpp, kvp] + ([1.0 if feedforward else 0.0] if reference == 3 else [])
    servo = lb.add("servo", MatrixGain(np.array([row])))
    lb.connect(mux.get_output_port(), servo.get_input_port())
    command = servo.get_output_port()
    if period is not None:
        hold = lb.add("servo sample and hold", ZeroOrderHold(period, 1))
        lb.connect(command, hold.get_input_port())
        command = hold.get_output_port()
    lb.log("commanded_acceleration", command, ("f_prime",), publish_period=log_period)
    info.update(kp_prime=kpp, kv_prime=kvp, ki_prime=0.0, kp=m_hat * kpp, kv=m_hat * kvp, ki=0.0)
    if beta is None:
        comp = lb.add("model-based portion", MatrixGain(np.array([[m_hat]])))
        lb.connect(command, comp.get_input_port())
        return comp.get_output_port()
    # f = [m^, K_b] [f'; x; x'] + c: one MatrixGain, and the constant through an Adder.
    K, c = beta
    stacked = lb.add("[f'; x; x']", Multiplexer([1, 2]))
    lb.connect(command, stacked.get_input_port(0))
    lb.connect(state_port, stacked.get_input_port(1))
    comp = lb.add("model-based portion", MatrixGain(np.hstack([[[m_hat]], K])))
    lb.connect(stacked.get_output_port(), comp.get_input_port())
    if not np.any(c):
        return comp.get_output_port()
    constant = lb.add("beta^ constant", ConstantVectorSource(c))
    total = lb.add("m^ f' + beta^", Adder(2, 1))
    lb.connect(comp.get_output_port(), total.get_input_port(0))
    lb.connect(constant.get_output_port(), total.get_input_port(1))
    return total.get_output_port()
