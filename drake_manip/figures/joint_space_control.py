# Fig 7.19: joint-space dynamic control (computed torque), exact and with a wrong model (7.63-7.68).
"""Joint-space dynamic control (section 7.6.2, Fig 7.19).

The two-link arm under gravity, with joint friction, tracks a quintic joint
trajectory with the computed-torque controller

    tau' = q''_d - k'_v (q' - q'_d) - k'_p (q - q_d)   (7.67)
    tau  = M^(q) tau' + v^(q, q') + g^(q)             (7.64)

Compared with the chapter:

- perfect model, starting off the trajectory: each joint's error follows its
  own e'' + k'_v e' + k'_p e = 0 (7.68), in closed form;
- the linearized closed loop (Drake's ``Linearize`` of the whole Diagram with
  the continuous plant) has the designed poles -zeta omega +- i omega sqrt(1 - zeta^2);
- control model with every mass and inertia s times the true one (s = 1.2, the
  ``mass_scale`` option) and no friction: the motion is the solution of (7.65), q'' = M^-1 [M^ tau' + (v^ - v) + (g^ - g)] - M^-1 b q',
  integrated independently (RK4 on the closed forms of 7.53);
- Drake's C++ ``InverseDynamicsController`` with the same gains in the same
  loop gives the same motion;
- independent PD with gravity compensation at the same frequency tracks worse
  than computed torque even with the wrong model.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from .._checks import check_positive
from ..design import analyze_second_order, pole_tolerance, unit_mass_gains
from ..loops.joint_loops import build_computed_torque_loop, build_independent_pd_loop
from ..robots.models import make_plant
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.trajectories import quintic_segment
from ..design.two_link import two_link_terms
from . import Comparison, Figure, FigureRun, register
from ._options import design_options, duration_or_default, integrate_rk4

__all__ = ["FIGURE", "diagram", "predict_7_65", "run"]

PRECISE = dict(integrator="runge_kutta5", accuracy=1e-10)
DAMPING = (0.4, 0.25)
Q_START = np.array([-0.3, 0.6])
Q_GOAL = np.array([0.9, -0.4])
T_MOVE = 1.5
E0 = np.array([0.1, -0.1])
MASS_SCALE = 1.2  # the control model's masses / the true ones (the default of mass_scale)


def predict_7_65(trajectory, params, estimates, kp, kv, x0, duration, step=1e-3):
    """Integrates (7.65) with the closed forms of (7.53) (RK4), an independent prediction.

    q'' = M^-1 [M^ tau' + (v^ - v) + (g^ - g) - b q'], tau' of (7.67).

    Returns:
        ``(t, x)`` with x = [q; q'].
    """
    velocity, acceleration = trajectory.derivative(1), trajectory.derivative(2)
    t_end = trajectory.end_time()
    q_end = trajectory.value(t_end).ravel()
    b = np.asarray(params.damping)

    def rate(t, x):
        q, w = x[:2], x[2:]
        if t <= t_end:
            qd = trajectory.value(t).ravel()
            wd, ad = velocity.value(t).ravel(), acceleration.value(t).ravel()
        else:
            qd, wd, ad = q_end, np.zeros(2), np.zeros(2)
        tau_prime = ad - kv * (w - wd) - kp * (q - qd)
        true, est = two_link_terms(q, w, params), two_link_terms(q, w, estimates)
        rhs = est.M @ tau_prime + (est.v - true.v) + (est.g - true.g) - b * w
        return np.concatenate([w, np.linalg.solve(true.M, rhs)])

    return integrate_rk4(rate, x0, duration, step, breaks=(t_end,))


def _error(result):
    return result["state"].values[:, :2] - result["desired"].values[:, :2]


_design = design_options(6.0, 0.7)  # omega [rad/s], zeta


def _gains(omega, zeta):
    """k'_p = omega^2, k'_v = 2 zeta omega on each joint (7.27, 7.28)."""
    kp_unit, kv_unit = unit_mass_gains(omega, zeta)
    return np.full(2, kp_unit), np.full(2, kv_unit)


def _trajectory():
    """q_d(t): the quintic from Q_START to Q_GOAL in T_MOVE."""
    return quintic_segment(0.0, T_MOVE, Q_START, Q_GOAL)


def _perfect_loop(kp, kv, trajectory):
    """Computed torque with a perfect model: the figure's Diagram."""
    return build_computed_torque_loop(plant_params=dict(damping=DAMPING), kp=kp, kv=kv,
                                      desired=trajectory, name="Fig 7.19 computed torque")


def _mass_scale(mass_scale) -> float:
    """The wrong model's mass scale: the option, checked, or :data:`MASS_SCALE`."""
    return MASS_SCALE if mass_scale is None else check_positive("mass_scale", mass_scale)


def diagram(omega=None, zeta=None, mass_scale=None):
    """The Diagram of computed torque with a perfect model, not simulated.

    ``omega``, ``zeta``, ``mass_scale`` as in :func:`run`.
    """
    _mass_scale(mass_scale)
    return _perfect_loop(*_gains(*_design(omega, zeta)), _trajectory()).diagram


def run(duration=None, omega=None, zeta=None, mass_scale=None) -> FigureRun:
    """Computed torque with a perfect and a wrong model, against (7.65-7.68) and Drake's controller.

    Args:
        duration: Simulated time [s] (default 3 s; the quintic ends at 1.5 s).
        omega: Designed closed-loop frequency [rad/s] (default 6).
        zeta: Designed damping ratio (default 0.7).
        mass_scale: s, the wrong model's masses and inertias over the true ones (default 1.2):
            its motion follows (7.65).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    scale = _mass_scale(mass_scale)
    error = f"{100 * (scale - 1):+.0f}% mass error"
    kp, kv = _gains(omega, zeta)
    trajectory = _trajectory()
    plant_params = dict(damping=DAMPING)
    perfect = _perfect_loop(kp, kv, trajectory)
    wrong = build_computed_torque_loop(plant_params=plant_params, kp=kp, kv=kv,
                                       mass_scale=scale, include_damping=False,
                                       desired=trajectory,
                                       name=f"Fig 7.19 computed torque, {error}, no friction")
    drake_model, _ = make_plant("two_link_arm", **plant_params)
    drake = build_computed_torque_loop(
        plant_params=plant_params, control_model=drake_model, desired=trajectory,
        controller=InverseDynamicsController(drake_model, kp, np.zeros(2), kv, True),
        name="Fig 7.19 with Drake's InverseDynamicsController")
    independent = build_independent_pd_loop(plant_params=plant_params, omega=omega, zeta=zeta,
                                            nominal_positions=Q_START, desired=trajectory,
                                            gravity_compensation=True, coupling=False,
                                            name="independent PD + g^(q)")
    x_off = dict(positions=Q_START + E0)
    results = dict(perfect=perfect.simulate(duration, **x_off, **PRECISE),
                   model_error=wrong.simulate(duration, positions=Q_START, **PRECISE),
                   drake=drake.simulate(duration, **x_off, **PRECISE),
                   independent_pd=independent.simulate(duration, positions=Q_START, **PRECISE))

    s = results["perfect"]["state"]
    e = _error(results["perfect"])
    kp_unit, kv_unit = unit_mass_gains(omega, zeta)  # (7.27, 7.28)
    unit = analyze_second_order(1.0, kv_unit, kp_unit)
    e_pred = np.column_stack([unit.response(s.time, E0[i], 0.0) for i in range(2)])  # (7.68)

    context = perfect.create_context(positions=Q_START, velocities=[0.0, 0.0])
    # At rest on the trajectory's start (q_d = Q_START, q'_d = q''_d = 0 for t <= 0).
    poles = np.linalg.eigvals(Linearize(perfect.diagram, context, InputPortSelection.kNoInput,
                                        OutputPortSelection.kNoOutput).A())
    designed = np.array([-zeta * omega + sgn * omega * np.sqrt(complex(zeta**2 - 1))
                         for sgn in (1, -1) for _ in range(2)])
    pole_error = float(max(np.min(np.abs(designed - p)) for p in poles))

    params = wrong.info["params"]
    estimates = wrong.info["estimates"]
    t_pred, x_pred = predict_7_65(trajectory, params, estimates, kp, kv,
                                  np.concatenate([Q_START, [0.0, 0.0]]), duration)
    sw = results["model_error"]["state"]
    model_gap = float(np.max(np.abs(sw.at(t_pred) - x_pred)))
    drake_gap = float(np.max(np.abs(results["drake"]["state"].at(s.time) - s.values)))
    peak_ct = float(np.max(np.abs(_error(results["model_error"]))))
    peak_pd = float(np.max(np.abs(_error(results["independent_pd"]))))

    comparisons = [
        Comparison("perfect model: max |e_i - closed form of (7.68)| [rad]", 0.0,
                   float(np.max(np.abs(e - e_pred))), 1e-6, "=", "7.66-7.68"),
        Comparison("perfect model: max |pole of Linearize - designed pole| [rad/s]", 0.0,
                   pole_error, pole_tolerance(omega, zeta), "=", "7.68"),
        Comparison(f"{error}, no friction: max |x - (7.65) integrated| [rad, rad/s]", 0.0,
                   model_gap, 1e-6, "=", "7.65"),
        Comparison("Drake's InverseDynamicsController, same gains: max |x - ours| [rad, rad/s]",
                   0.0, drake_gap, 1e-6, "=", "7.64, 7.67"),
        Comparison(f"peak tracking error [rad]: computed torque ({error}) < independent PD + g^",
                   peak_pd, peak_ct, 0.0, "<", "7.64 vs 7.59"),
    ]

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        for i in range(2):
            plot_simulated(ax, s.time, e[:, i], f"e{i + 1}, perfect model")
            plot_prediction(ax, s.time, e_pred[:, i], "(7.68) closed form" if i == 0 else None)
        finish_axes(ax, "joint error e = q - q_d [rad]", fontsize=6,
                    title=f"perfect model, omega = {omega:g}, zeta = {zeta:g}")
        ax = fig.add_subplot(1, 2, 2)
        ew, ep = _error(results["model_error"]), _error(results["independent_pd"])
        tw, tp = sw.time, results["independent_pd"]["state"].time
        xd_pred = x_pred[:, :2] - results["model_error"]["desired"].at(t_pred)[:, :2]
        for i in range(2):
            plot_simulated(ax, tw, ew[:, i], f"e{i + 1}, computed torque, {error}, no friction")
            plot_simulated(ax, tp, ep[:, i], f"e{i + 1}, independent PD + g^", alpha=0.7)
            plot_prediction(ax, t_pred, xd_pred[:, i], "(7.65) integrated" if i == 0 else None)
        finish_axes(ax, "joint error e = q - q_d [rad]", fontsize=6, title="model error vs no model")

    return FigureRun(
        diagram=perfect.diagram, results=results, comparisons=comparisons, plot=plot,
        notes=dict(omega=omega, zeta=zeta, kp_prime=kp, kv_prime=kv, q_start=Q_START,
                   q_goal=Q_GOAL, t_move=T_MOVE, initial_error=E0, mass_scale=scale,
                   damping=DAMPING, estimates=dataclasses.asdict(estimates),
                   poles=[str(p) for p in poles], **PRECISE))


FIGURE = register(Figure(
    name="fig7_19", number="7.19", title="Joint-space dynamic control (computed torque)",
    section="7.6", equations=("7.63", "7.64", "7.65", "7.66", "7.67", "7.68"),
    run=run, options=("omega", "zeta", "mass_scale"), default_duration=3.0, min_duration=3.0,
    diagram=diagram,
    # Within the 1000 N m effort limit: the first command M^ k'_p e(0) is about 0.38 omega^2 N m.
    # Computed torque tracks better than independent PD + g^ (its last comparison) for model
    # errors from -20 % (peak error 0.114 rad against 0.115 rad) to +50 % (0.103 rad); at -50 %
    # and +100 % it does not (0.36 and 0.16 rad).
    ranges=(("omega", 0.1, 40.0), ("mass_scale", 0.8, 1.5)),
    blocks=("desired trajectory q_d(t)", "servo tau' = q''_d - k'_v e' - k'_p e (7.67)",
            "decoupling M^ tau' + v^ + g^ (7.64)", "plant")))
