# Fig 7.2: a spring-damper at the end effector through the Jacobian transpose, tau = J^T F (7.69-7.74).
"""Potential-field control of the end effector (section 7.7, Fig 7.2).

The goal potential V_goal = 1/2 k_p |x - x_goal|^2 (7.69) and the damping
-k_v x' act at the end effector; the joints apply the force through J^T
(:class:`~drake_manip.control.jacobian_transpose.JacobianTransposeController`).  The
chapter's claims, measured:

- the energy never increases and falls by exactly the dissipated work,
  E(0) - E(t) = integral of x'^T K_v x' dt (7.74), with E = K + V_goal when
  gravity is compensated and E = K + V_gravity + V_goal when it is not;
- with compensation the arm comes to rest at the goal (asymptotic stability,
  non-redundant arm away from singularities);
- without compensation it rests where the spring balances gravity,
  J^T K_p (x - x_goal) = -g(q): the prediction solves this equation with the
  closed-form two-link model (7.53);
- on the 7-DOF arm (position task, gravity compensated, joint damping for the
  self-motion) E = K + V_goal never increases either; a Meshcat replay of the
  run is written as ``replay.html``.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource

from ..control.jacobian_transpose import JacobianTransposeController
from ..robots.models import add_model_to_builder, make_plant
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..output.replay import REPLAY_FILE, Replay
from ..loops.simulation import LoopBuilder
from ..control.task_space import OperationalTask
from ..design.two_link import two_link_jacobian, two_link_position, two_link_terms
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default

__all__ = ["FIGURE", "build_two_link", "build_seven_dof", "diagram", "rest_point", "run"]

KP, KV = 60.0, 8.0  # N/m, N s/m
GOAL = np.array([0.6, 1.2])  # (x, z) of the vertical two-link arm [m]
Q0, V0 = np.array([-0.3, 1.2]), np.array([1.0, -0.5])
IIWA_Q0 = np.array([0.2, 0.5, -0.3, -1.4, 0.4, 0.8, 0.1])
IIWA_GOAL = np.array([0.5, 0.2, 0.6])
IIWA_KP, IIWA_KV, IIWA_JOINT_DAMPING = 400.0, 40.0, 0.5
PRECISE = dict(integrator="runge_kutta5", accuracy=1e-9, max_step=2e-3)
PLANE_TASK = OperationalTask(axes=("x", "z"))
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def _goal_pose(p):
    return np.concatenate([IDENTITY, p])


def build_two_link(*, gravity_compensation=True):
    """The loop of Fig 7.2 on the vertical two-link arm (a ControlLoop)."""
    title = "Fig 7.2 potential field" + ("" if gravity_compensation else " (no gravity compensation)")
    loop = LoopBuilder(title)
    plant, _ = make_plant("two_link_arm")
    model, _ = make_plant("two_link_arm")
    loop.add("plant", plant)
    jt = loop.add("tau = J^T(-k_p (x - x_goal) - k_v x')" + (" + g^" if gravity_compensation else ""),
                  JacobianTransposeController(model, PLANE_TASK, kp=KP, kv=KV,
                                              gravity_compensation=gravity_compensation))
    goal = loop.add("x_goal", ConstantVectorSource(_goal_pose([GOAL[0], 0.0, GOAL[1]])))
    loop.connect(plant.get_state_output_port(), jt.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), jt.get_input_port_X_WE_desired())
    loop.connect(jt.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), ["q1", "q2", "q1dot", "q2dot"])
    loop.log("V_goal", jt.get_output_port_goal_potential(), ["V_goal"])
    return loop.build(plant)


def build_seven_dof(*, with_replay=True):
    """Fig 7.2 on the 7-DOF arm: (ControlLoop, Replay or None)."""
    loop = LoopBuilder("Fig 7.2 potential field, 7-DOF arm")
    plant, scene_graph, _ = add_model_to_builder(loop.builder, "iiwa14")
    model, _ = make_plant("iiwa14")
    jt = loop.add("tau = J^T(-k_p (x - x_goal) - k_v x') + g^ - k_q q'",
                  JacobianTransposeController(model, OperationalTask.position(), kp=IIWA_KP,
                                              kv=IIWA_KV, gravity_compensation=True,
                                              joint_damping=IIWA_JOINT_DAMPING))
    goal = loop.add("x_goal", ConstantVectorSource(_goal_pose(IIWA_GOAL)))
    loop.connect(plant.get_state_output_port(), jt.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), jt.get_input_port_X_WE_desired())
    loop.connect(jt.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port())
    loop.log("V_goal", jt.get_output_port_goal_potential(), ["V_goal"])
    replay = Replay(loop.builder, scene_graph) if with_replay else None
    return loop.build(plant), replay


def diagram():
    """The Diagram :func:`run` returns, built without simulating it.

    Returns:
        The Diagram of Fig 7.2 on the two-link arm, gravity compensated.
    """
    return build_two_link(gravity_compensation=True).diagram


def rest_point(q_guess, *, kp=KP, goal=GOAL, iterations=50):
    """q* with g(q*) + J(q*)^T k_p (f(q*) - x_goal) = 0 (Newton on the closed forms of 7.53)."""
    q = np.asarray(q_guess, dtype=float).copy()

    def residual(q):
        return two_link_terms(q).g + two_link_jacobian(q).T @ (kp * (two_link_position(q) - goal))

    for _ in range(iterations):
        r = residual(q)
        h = 1e-7
        D = np.column_stack([(residual(q + h * e) - residual(q - h * e)) / (2 * h) for e in np.eye(2)])
        step = np.linalg.solve(D, -r)
        q += step
        if np.linalg.norm(step) < 1e-13:
            break
    return q


def _two_link_energy(x, compensated):
    q, v = x[:2], x[2:]
    terms = two_link_terms(q, v)
    K = 0.5 * v @ terms.M @ v
    e = two_link_position(q) - GOAL
    V = 0.5 * KP * e @ e
    if not compensated:
        V += 9.81 * (2.0 * np.sin(q[0]) + 1.0 * (np.sin(q[0]) + np.sin(q[0] + q[1])))
    return K + V


def _dissipated(t, x):
    power = np.array([KV * np.sum((two_link_jacobian(s[:2]) @ s[2:]) ** 2) for s in x])
    return np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])


def run(duration=None) -> FigureRun:
    """Simulates Fig 7.2 on the two-link arm (with and without gravity compensation) and the 7-DOF arm.

    Args:
        duration: Simulated time of the two-link runs [s] (default 6); the
            7-DOF run lasts half as long.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    results, comparisons, series = {}, [], {}
    for compensated in (True, False):
        loop = build_two_link(gravity_compensation=compensated)
        key = "compensated" if compensated else "uncompensated"
        result = loop.simulate(duration, positions=Q0, velocities=V0, **PRECISE)
        results[key] = result
        t, x = result["state"].time, result["state"].values
        E = np.array([_two_link_energy(s, compensated) for s in x])
        W = _dissipated(t, x)
        series[key] = (t, x, E, W)
        label = "with g^" if compensated else "without g^"
        comparisons.append(Comparison(f"largest rise of E between samples, {label} [J]", 0.0,
                                      float(max(np.max(np.diff(E)), 0.0)), 1e-8 * abs(E[0]), "=",
                                      "7.74"))
        comparisons.append(Comparison(f"E(0) - E(T) against dissipated work, {label} [J]",
                                      float(W[-1]), float(E[0] - E[-1]),
                                      1e-3 * abs(W[-1]), "=", "7.74"))
        if compensated:
            loop_main = loop
            err = float(np.linalg.norm(two_link_position(x[-1, :2]) - GOAL))
            comparisons.append(Comparison("final |x - x_goal| with g^ [m]", 0.0, err, 1e-3, "=",
                                          "7.72-7.74"))
        else:
            q_star = rest_point(np.array([-0.4, 1.6]))
            x_star = two_link_position(q_star)
            series["rest"] = x_star
            comparisons.append(Comparison(
                "rest point without g^: |x(T) - x*| where J^T k_p (x* - x_goal) = -g [m]", 0.0,
                float(np.linalg.norm(two_link_position(x[-1, :2]) - x_star)), 1e-3, "=", "7.71"))

    loop7, replay = build_seven_dof()
    with replay.recording():
        result7 = loop7.simulate(0.5 * duration, positions=IIWA_Q0, velocities=np.zeros(7),
                                 integrator="runge_kutta3", accuracy=1e-8, max_step=5e-3)
    results["seven_dof"] = result7
    plant = loop7.plant
    context = plant.CreateDefaultContext()
    frame = plant.GetFrameByName("end_effector")
    E7 = []
    for s in result7["state"].values:
        plant.SetPositions(context, s[:7])
        e = frame.CalcPoseInWorld(context).translation() - IIWA_GOAL
        E7.append(0.5 * s[7:] @ plant.CalcMassMatrix(context) @ s[7:] + 0.5 * IIWA_KP * e @ e)
    E7 = np.array(E7)
    t7 = result7["state"].time
    comparisons.append(Comparison("7-DOF: largest rise of E = K + V_goal between samples [J]", 0.0,
                                  float(max(np.max(np.diff(E7)), 0.0)), 1e-7 * E7[0], "=", "7.74"))
    comparisons.append(Comparison("7-DOF: E(T) / E(0)", 0.05, float(E7[-1] / E7[0]), 0.0, "<",
                                  "7.74"))

    def plot(fig):
        ax = fig.add_subplot(1, 3, 1)
        for key, label in (("compensated", "with g^"), ("uncompensated", "without g^")):
            _, x, _, _ = series[key]
            p = np.array([two_link_position(s[:2]) for s in x])
            plot_simulated(ax, p[:, 0], p[:, 1], f"end effector, {label}")
        ax.plot(*GOAL, "k*", markersize=11, label="x_goal")
        ax.plot(*series["rest"], "ko", markerfacecolor="none", markersize=9,
                label="predicted rest without g^")
        ax.set_aspect("equal", adjustable="datalim")
        finish_axes(ax, "z [m]", xlabel="x [m]", fontsize=7, title="two-link arm, vertical plane")
        ax = fig.add_subplot(1, 3, 2)
        for key, label in (("compensated", "K + V_goal"), ("uncompensated", "K + V_g + V_goal")):
            t, _, E, W = series[key]
            plot_simulated(ax, t, E, f"{label} (simulated)")
            plot_prediction(ax, t, E[0] - W, "E(0) - dissipated work (7.74)")
        finish_axes(ax, "energy E [J]", fontsize=7, title="energy never increases")
        ax = fig.add_subplot(1, 3, 3)
        plot_simulated(ax, t7, E7, "7-DOF: K + V_goal")
        plot_simulated(ax, t7, result7["V_goal"]["V_goal"], "V_goal", alpha=0.7)
        finish_axes(ax, "energy [J]", fontsize=7, title="iiwa14, position task")

    notes = dict(kp=KP, kv=KV, goal=GOAL.tolist(), q0=Q0.tolist(), v0=V0.tolist(),
                 iiwa_q0=IIWA_Q0.tolist(), iiwa_goal=IIWA_GOAL.tolist(), iiwa_kp=IIWA_KP,
                 iiwa_kv=IIWA_KV, iiwa_joint_damping=IIWA_JOINT_DAMPING,
                 rest_point=series["rest"].tolist())
    return FigureRun(diagram=loop_main.diagram, results=results, comparisons=comparisons,
                     plot=plot, notes=notes, attachments={REPLAY_FILE: replay.html})


FIGURE = register(Figure(
    name="fig7_02", number="7.2", title="End-effector potential field through the Jacobian transpose",
    section="7.7", equations=("7.69", "7.70", "7.71", "7.72", "7.73", "7.74"),
    run=run, options=(), default_duration=6.0, min_duration=5.0, diagram=diagram,
    blocks=("x_goal", "tau = J^T(-k_p (x - x_goal) - k_v x') + g^", "plant")))
