# Fig 7.17 and 7.18: independent joint PD on multi-link arms, its stability (7.59-7.62) and the coupling it ignores.
"""Independent joint PD (section 7.6, Fig 7.17 and 7.18).

Fig 7.17: each joint of the two-link arm (and of the RP arm) gets its own PD,
designed as a unit mass scaled by the joint's inertia m_ii at the starting
configuration (7.56, 7.57).  The chapter's predictions:

- the loop is asymptotically stable (7.6.1): without gravity the arm comes to
  rest at q_d; the energy K + V_gravity + V_d never increases (7.62);
- with gravity and no compensation it rests where k_p (q - q_d) balances g(q),
  found here by Newton's method on the closed-form g of (7.53);
- the design ignores the coupling: the linearized closed loop at q_d has the
  poles of M(q_d) q'' + k_v q' + k_p (q - q_d) = 0 with the full M of (7.53),
  not the designed ones.

Fig 7.18: the coupling seen as a disturbance on each joint's loop while the
arm tracks a trajectory under gravity, logged by
:class:`~drake_manip.control.coupling.JointCoupling` and compared with the terms of
the scalar equations (7.54, 7.55) evaluated on the logged motion; each
joint's own 1-DOF loop, driven by that disturbance, reproduces its motion.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.primitives import Linearize
from pydrake.systems.framework import InputPortSelection, OutputPortSelection

from ..design import analyze_second_order, unit_mass_gains
from ..loops.joint_loops import build_independent_pd_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.trajectories import quintic_segment
from ..design.two_link import two_link_terms
from . import Comparison, Figure, FigureRun, register
from ._options import design_options, duration_or_default, integrate_rk4

__all__ = ["FIGURE_7_17", "FIGURE_7_18", "coupled_poles", "design_poles", "diagram_7_17",
           "diagram_7_18", "rest_point", "run_7_17", "run_7_18"]

PRECISE = dict(integrator="runge_kutta5", accuracy=1e-10)
Q_START = np.array([0.0, 1.0])
Q_GOAL = np.array([1.2, -0.4])
RP_START = np.array([0.0, 0.75])
RP_GOAL = np.array([1.0, 0.95])
T_MOVE_7_18 = 1.5  # duration of Fig 7.18's quintic [s]


def design_poles(omega, zeta, n=2) -> np.ndarray:
    """The decoupled design's poles -zeta omega +- omega sqrt(zeta^2 - 1), per joint."""
    w = np.broadcast_to(np.asarray(omega, dtype=float), (n,))
    z = np.broadcast_to(np.asarray(zeta, dtype=float), (n,))
    roots = [(-zi * wi + s * wi * np.sqrt(complex(zi * zi - 1))) for wi, zi in zip(w, z)
             for s in (1, -1)]
    return np.array(roots)


def coupled_poles(M, kp, kv, damping=(0.0, 0.0), stiffness=None) -> np.ndarray:
    """Poles of M q'' + (k_v + b) q' + (k_p + dg/dq) (q - q_d) = 0, the coupled linearization."""
    n = len(kp)
    K = np.diag(kp) + (np.zeros((n, n)) if stiffness is None else stiffness)
    D = np.diag(np.asarray(kv) + np.asarray(damping))
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ D]])
    return np.linalg.eigvals(A)


def _distance(poles, reference) -> float:
    """Largest distance of a pole from the nearest reference pole."""
    return float(max(np.min(np.abs(reference - p)) for p in poles))


def _linearized_poles(loop, q_d):
    context = loop.create_context(positions=q_d, velocities=np.zeros(len(q_d)))
    linear = Linearize(loop.diagram, context, InputPortSelection.kNoInput,
                       OutputPortSelection.kNoOutput)
    return np.linalg.eigvals(linear.A())


def rest_point(kp, q_d, params=None, q=None) -> np.ndarray:
    """Solves k_p (q - q_d) + g(q) = 0 (section 7.6.1) by Newton's method on (7.53)'s g."""
    q = np.array(q_d if q is None else q, dtype=float)
    for _ in range(60):
        r = kp * (q - q_d) + two_link_terms(q, params=params).g
        h = 1e-7
        J = np.column_stack([(two_link_terms(q + h * e, params=params).g
                              - two_link_terms(q - h * e, params=params).g) / (2 * h)
                             for e in np.eye(len(q))])
        step = np.linalg.solve(np.diag(kp) + J, r)
        q = q - step
        if np.max(np.abs(step)) < 1e-14:
            break
    return q


def _rp_mass_diagonal(params, d2):
    return np.array([params.izz1 + params.m1 * params.l1**2 + params.izz2 + params.m2 * d2**2,
                     params.m2])


def _two_link_loop_7_17(omega, zeta):
    """Fig 7.17 on the horizontal two-link arm (no gravity): the figure's Diagram."""
    return build_independent_pd_loop(
        plant_params=dict(plane="horizontal"), omega=omega, zeta=zeta,
        nominal_positions=Q_START, desired=Q_GOAL, coupling=False,
        name="Fig 7.17 independent joint PD, two-link arm")


_design_7_17 = design_options(4.0, 0.7)  # omega [rad/s], zeta


def diagram_7_17(omega=None, zeta=None):
    """The Diagram of independent joint PD on the horizontal two-link arm, not simulated.

    ``omega``, ``zeta`` as in :func:`run_7_17`.
    """
    return _two_link_loop_7_17(*_design_7_17(omega, zeta)).diagram


def run_7_17(duration=None, omega=None, zeta=None) -> FigureRun:
    """Independent PD: stability, rest under gravity, coupled poles (Fig 7.17, 7.6.1)."""
    duration = duration_or_default(duration, FIGURE_7_17.default_duration)
    omega, zeta = _design_7_17(omega, zeta)
    flat = _two_link_loop_7_17(omega, zeta)
    upright = build_independent_pd_loop(
        omega=omega, zeta=zeta, nominal_positions=Q_START, desired=Q_GOAL, coupling=False,
        energy=True, name="Fig 7.17 independent joint PD under gravity")
    rp = build_independent_pd_loop(
        "rp_arm", plant_params=dict(plane="horizontal"), omega=omega, zeta=zeta,
        nominal_positions=RP_START, desired=RP_GOAL, coupling=False,
        name="Fig 7.17 independent joint PD, RP arm")
    results = dict(
        two_link=flat.simulate(duration, positions=Q_START, **PRECISE),
        gravity=upright.simulate(duration, positions=Q_START, **PRECISE),
        rp_arm=rp.simulate(duration, positions=RP_START, **PRECISE))
    s, sg, sr = results["two_link"]["state"], results["gravity"]["state"], results["rp_arm"]["state"]
    kp, kv = flat.info["kp"], flat.info["kv"]

    designed = design_poles(omega, zeta)
    two_link_measured = _linearized_poles(flat, Q_GOAL)
    two_link_predicted = coupled_poles(two_link_terms(Q_GOAL, params=flat.info["params"]).M, kp, kv)
    rp_params = rp.info["params"]
    rp_measured = _linearized_poles(rp, RP_GOAL)
    rp_predicted = coupled_poles(np.diag(_rp_mass_diagonal(rp_params, RP_GOAL[1])),
                                 rp.info["kp"], rp.info["kv"])
    rest = rest_point(upright.info["kp"], Q_GOAL, upright.info["params"])
    total = results["gravity"]["energy"]["total"]
    q_final = s.final[:2]

    comparisons = [
        Comparison("two-link, no gravity: |q(T) - q_d| [rad]", 0.0,
                   float(np.max(np.abs(q_final - Q_GOAL))), 1e-4, "=", "7.59-7.62"),
        Comparison("two-link: largest |pole - design pole| at q_d [rad/s]",
                   _distance(two_link_predicted, designed), _distance(two_link_measured, designed),
                   1e-9, "=", "7.53, 7.56, 7.57"),
        Comparison("two-link, gravity: |q(T) - rest where k_p (q - q_d) = -g(q)| [rad]", 0.0,
                   float(np.max(np.abs(sg.final[:2] - rest))), 1e-6, "=", "7.6.1"),
        Comparison("two-link, gravity: steady-state error |rest - q_d| [rad]",
                   float(np.max(np.abs(rest - Q_GOAL))), float(np.max(np.abs(sg.final[:2] - Q_GOAL))),
                   1e-6, "=", "7.6.1"),
        Comparison("largest increase of K + V_gravity + V_d [J]", 1e-6,
                   float(max(0.0, np.max(np.diff(total)))), 0.0, "<", "7.62"),
        Comparison("RP arm: largest |pole - design pole| at q_d [rad/s]",
                   _distance(rp_predicted, designed), _distance(rp_measured, designed), 1e-9, "=",
                   "7.56, 7.57"),
        Comparison("RP arm, no gravity: |q(T) - q_d| [rad, m]", 0.0,
                   float(np.max(np.abs(sr.final[:2] - RP_GOAL))), 1e-4, "=", "7.59-7.62"),
    ]

    kp_unit, kv_unit = unit_mass_gains(omega, zeta)  # (7.27, 7.28)
    unit = analyze_second_order(1.0, kv_unit, kp_unit)

    def plot(fig):
        ax = fig.add_subplot(2, 2, 1)
        for i in range(2):
            plot_simulated(ax, s.time, s[f"q{i + 1}"], f"q{i + 1}")
            plot_prediction(ax, s.time, unit.response(s.time, Q_START[i], 0.0, x_eq=Q_GOAL[i]),
                            "decoupled design (7.56, 7.57)" if i == 0 else None)
        finish_axes(ax, "joint angle [rad]", fontsize=6, title="two-link arm, no gravity")
        ax = fig.add_subplot(2, 2, 2)
        for i in range(2):
            plot_simulated(ax, sg.time, sg[f"q{i + 1}"], f"q{i + 1}")
            ax.axhline(rest[i], color="black", linestyle=":", linewidth=1.0,
                       label="rest: k_p (q - q_d) = -g(q)" if i == 0 else None)
            ax.axhline(Q_GOAL[i], color="gray", linewidth=0.6, label="q_d" if i == 0 else None)
        finish_axes(ax, "joint angle [rad]", fontsize=6, title="with gravity, no compensation")
        ax = fig.add_subplot(2, 2, 3)
        e = results["gravity"]["energy"]
        for label in ("kinetic", "potential", "controller_potential", "total"):
            plot_simulated(ax, e.time, e[label], label)
        finish_axes(ax, "energy [J]", fontsize=6, title="K + V_gravity + V_d never increases (7.62)")
        ax = fig.add_subplot(2, 2, 4)
        ax.plot(designed.real, designed.imag, "o", markerfacecolor="none", color="black",
                markersize=9, label="design")
        ax.plot(two_link_measured.real, two_link_measured.imag, "x", label="two-link, Linearize")
        ax.plot(two_link_predicted.real, two_link_predicted.imag, "+", color="black",
                label="M(q_d) of (7.53)")
        ax.plot(rp_measured.real, rp_measured.imag, "x", label="RP arm, Linearize")
        finish_axes(ax, "Im s [rad/s]", xlabel="Re s [rad/s]", fontsize=6, title="poles at q_d")

    return FigureRun(diagram=flat.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(omega=omega, zeta=zeta, q_start=Q_START, q_goal=Q_GOAL,
                                kp=kp, kv=kv, rest=rest, rp_start=RP_START, rp_goal=RP_GOAL,
                                **PRECISE))


def _closed_form_coupling(q, w, a, params):
    """-(m12 q2'', m21 q1''), -(m112 q1'q2' + m122 q2'^2, -m112/2 q1'^2), -g of (7.54, 7.55)."""
    t = two_link_terms(q, w, params)
    inertial = -np.array([t.M[0, 1] * a[1], t.M[1, 0] * a[0]])
    velocity = -np.array([t.m112 * w[0] * w[1] + t.m122 * w[1] ** 2, -0.5 * t.m112 * w[0] ** 2])
    return inertial, velocity, -t.g


def _tracking_loop_7_18(omega, zeta):
    """Fig 7.18: the arm under gravity tracking a quintic from Q_START to Q_GOAL, coupling logged."""
    trajectory = quintic_segment(0.0, T_MOVE_7_18, Q_START, Q_GOAL)
    return build_independent_pd_loop(omega=omega, zeta=zeta, nominal_positions=Q_START,
                                     desired=trajectory, name="Fig 7.18 coupled n-DOF control")


_design_7_18 = design_options(6.0, 1.0)  # omega [rad/s], zeta


def diagram_7_18(omega=None, zeta=None):
    """The Diagram of the tracking loop whose coupling torques the figure shows, not simulated.

    ``omega``, ``zeta`` as in :func:`run_7_18`.
    """
    return _tracking_loop_7_18(*_design_7_18(omega, zeta)).diagram


def run_7_18(duration=None, omega=None, zeta=None) -> FigureRun:
    """The coupling torques each joint's PD sees while the arm tracks under gravity (Fig 7.18)."""
    duration = duration_or_default(duration, FIGURE_7_18.default_duration)
    omega, zeta = _design_7_18(omega, zeta)
    loop = _tracking_loop_7_18(omega, zeta)
    result = loop.simulate(duration, positions=Q_START, **PRECISE)
    s, acc = result["state"], result["acceleration"]
    params, m0 = loop.info["params"], loop.info["nominal_inertias"]
    kp, kv = loop.info["kp"], loop.info["kv"]
    q, w, a = s.values[:, :2], s.values[:, 2:], acc.values
    terms = [_closed_form_coupling(q[k], w[k], a[k], params) for k in range(len(s.time))]
    closed = np.array([sum(parts) for parts in terms])  # (7.54, 7.55): d = inertial + velocity + gravity
    d = result["coupling"].values
    loop_d = result["loop_disturbance"].values
    residual = m0 * a - result["tau"].values - loop_d

    # Each joint alone: m_ii(q0) q_i'' = -k_p (q_i - q_d,i) - k_v (q_i' - q_d,i') + d_i(t).
    desired = result["desired"]

    def joint_alone(i):
        def rate(t, x):
            qd, vd = np.interp(t, desired.time, desired.values[:, i]), np.interp(
                t, desired.time, desired.values[:, 2 + i])
            di = np.interp(t, result["loop_disturbance"].time, loop_d[:, i])
            return np.array([x[1], (-kp[i] * (x[0] - qd) - kv[i] * (x[1] - vd) + di) / m0[i]])
        return integrate_rk4(rate, [Q_START[i], 0.0], duration, 1e-3)

    alone = [joint_alone(i) for i in range(2)]
    alone_error = max(float(np.max(np.abs(np.interp(ta, s.time, s.values[:, i]) - xa[:, 0])))
                      for i, (ta, xa) in enumerate(alone))
    comparisons = [
        Comparison("joint 1: peak coupling torque d1 of (7.54) [N m]",
                   float(np.max(np.abs(closed[:, 0]))), float(np.max(np.abs(d[:, 0]))), 1e-9, "=",
                   "7.54"),
        Comparison("joint 2: peak coupling torque d2 of (7.55) [N m]",
                   float(np.max(np.abs(closed[:, 1]))), float(np.max(np.abs(d[:, 1]))), 1e-9, "=",
                   "7.55"),
        Comparison("max |d - (7.54, 7.55) on the logged motion| [N m]", 0.0,
                   float(np.max(np.abs(d - closed))), 1e-9, "=", "7.54, 7.55"),
        Comparison("max |m_ii(q0) q_i'' - tau_i - d_i| [N m]", 0.0, float(np.max(np.abs(residual))),
                   1e-8, "=", "7.56, 7.57"),
        Comparison("max |q_i - its own PD loop driven by d_i(t)| [rad]", 0.0, alone_error, 1e-4,
                   "=", "Fig 7.18"),
    ]
    names = dict(inertial_coupling="inertial -m_ij q_j''", coriolis_centrifugal="Coriolis, centrifugal",
                 gravity="gravity -g_i", inertia_variation="inertia variation")

    def plot(fig):
        for i in range(2):
            ax = fig.add_subplot(1, 2, i + 1)
            for key, label in names.items():
                plot_simulated(ax, result[key].time, result[key].values[:, i], label)
            plot_simulated(ax, result["coupling"].time, d[:, i], "coupling d (JointCoupling)",
                           color="black", alpha=0.3)
            plot_prediction(ax, s.time, closed[:, i], f"(7.5{4 + i}) on the logged motion")
            finish_axes(ax, f"torque on joint {i + 1} [N m]", fontsize=6,
                        title=f"joint {i + 1}: disturbance its PD sees")

    return FigureRun(diagram=loop.diagram, results=dict(tracking=result), comparisons=comparisons,
                     plot=plot, notes=dict(omega=omega, zeta=zeta, q_start=Q_START, q_goal=Q_GOAL,
                                           t_move=T_MOVE_7_18, kp=kp, kv=kv, nominal_inertias=m0,
                                           **PRECISE))


FIGURE_7_17 = register(Figure(
    name="fig7_17", number="7.17", title="Independent joint PD on multi-link arms",
    section="7.6", equations=("7.56", "7.57", "7.58", "7.59", "7.60", "7.61", "7.62"),
    run=run_7_17, options=("omega", "zeta"), default_duration=8.0, min_duration=8.0, diagram=diagram_7_17,
    blocks=("goal q_d", "independent PD (7.59)", "plant")))

FIGURE_7_18 = register(Figure(
    name="fig7_18", number="7.18", title="Coupling torques as disturbances on each joint's PD",
    section="7.6", equations=("7.53", "7.54", "7.55", "7.56", "7.57"),
    run=run_7_18, options=("omega", "zeta"), default_duration=3.0, min_duration=3.0, diagram=diagram_7_18,
    blocks=("desired trajectory q_d(t)", "independent PD (7.59)", "plant",
            "coupling d = rest of the arm (Fig 7.18)")))
