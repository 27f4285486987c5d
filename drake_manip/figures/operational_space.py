# Fig 7.21: operational space dynamic control, F = Lambda^ F' + mu^ + p^, tau = J^T F (7.75-7.85).
"""Operational space dynamic control (section 7.7.2, Fig 7.21).

The diagram is the chapter's: a task-space trajectory x_d, x'_d, x''_d (a
straight line) feeds the unit-mass servo F' = x''_d - k'_v e' - k'_p e (7.85),
whose x and x' come from the arm's kinematics x = f(q), x' = J q'; the
model-based portion F = Lambda^ F' + mu^ + p^ (7.83) and tau = J^T F drive the
vertical two-link arm (gravity on).  Measured against the chapter:

- each task axis follows its own unit-mass error dynamics
  e'' + k'_v e' + k'_p e = 0 (7.84, 7.85), with different gains per axis:
  the closed-form solution from an initial error, to 1e-6;
- started on the line, the end effector stays on the straight line between
  the two points (to 1e-6);
- ``Linearize`` of the closed loop has the designed task poles
  -zeta omega +- i omega sqrt(1 - zeta^2);
- on the 7-DOF arm (:class:`~drake_manip.control.operational_space.OperationalSpaceController`,
  position and orientation, null-space posture task) the end effector tracks a
  circle with its orientation held; a second run with a swinging posture
  target moves the elbow but leaves the task error unchanged (to 1e-6), and is
  written as a Meshcat replay (``replay.html``);
- passing the two-link arm through its stretched singularity, the
  regularized Lambda keeps the torque at what the motion needs elsewhere.

With the ``mass_scale`` option s the two-link control model is s times the arm
(:func:`~drake_manip.robots.make_control_model`), the axes are no longer unit
masses, and both two-link runs are compared with the solution of (7.65) in the
task, Lambda x'' + mu + p = s (Lambda F' + mu + p) (:func:`mass_error_motion`):
the end effector leaves the straight line by what that equation predicts.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.primitives import Linearize, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from scipy.integrate import solve_ivp

from .._checks import check_positive
from ..robots import add_model_to_builder, frame_pose, make_control_model, make_plant
from ..control.operational_space import OperationalSpaceController, OperationalSpaceDecoupling
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..output.replay import REPLAY_FILE, Replay
from ..loops import connect_task_space_servo
from ..loops.simulation import LoopBuilder
from ..control.task_space import OperationalTask, TaskKinematics, TaskSpaceServo
from ..loops.task_trajectories import TaskTrajectorySource, circle, straight_line
from ..design import TwoLinkParams, two_link_jacobian, two_link_position, two_link_terms, unit_mass_gains
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default, omega_option, zeta_option

__all__ = ["FIGURE", "build_two_link", "build_seven_dof", "design_poles", "diagram",
           "mass_error_motion", "run", "singular_pass"]

PLANE_TASK = OperationalTask(axes=("x", "z"))
Q_START = np.array([-0.5, 1.9])
P_END = np.array([1.4, 0.9])  # (x, z) [m]
T_MOVE = 1.5
INITIAL_ERROR_Q = np.array([0.08, -0.1])  # joint offset of the run started off the line
OMEGA_RATIO = np.array([1.0, 1.5])  # z's frequency relative to x's: the axes differ
PRECISE = dict(integrator="runge_kutta5", accuracy=1e-11, max_step=5e-3)
IIWA_Q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
IIWA_OFFSET = np.array([0.0, 0.02, 0.0, -0.02, 0.0, 0.05, 0.0])


def _plane(p):
    return np.array([p[0], 0.0, p[1]])


def design_poles(omega, zeta) -> np.ndarray:
    """-zeta omega +- omega sqrt(zeta^2 - 1) per axis, sorted."""
    omega, zeta = np.atleast_1d(omega), np.atleast_1d(zeta) * np.ones_like(np.atleast_1d(omega))
    roots = np.sqrt((zeta**2 - 1.0).astype(complex))
    return np.sort_complex(np.concatenate([-zeta * omega + omega * roots,
                                           -zeta * omega - omega * roots]))


def build_two_link(omega, zeta, mass_scale=1.0):
    """Fig 7.21 on the vertical two-link arm, box by box (a ControlLoop).

    Args:
        omega: Per-axis task frequencies (x, z) [rad/s].
        zeta: Per-axis damping ratios.
        mass_scale: s, the control model's masses and inertias over the arm's: Lambda^ = s Lambda,
            mu^ = s mu, p^ = s p (1: the exact model).
    """
    loop = LoopBuilder("Fig 7.21 operational space dynamic control")
    plant, _ = make_plant("two_link_arm")
    if mass_scale == 1.0:
        model, _ = make_plant("two_link_arm")
    else:
        model, _ = make_control_model("two_link_arm", mass_scale=mass_scale)
    loop.add("plant", plant)
    p0 = two_link_position(Q_START)
    path = straight_line(0.0, T_MOVE, _plane(p0), _plane(P_END))
    source = loop.add("x_d, x'_d, x''_d (straight line)", TaskTrajectorySource(path))
    kinematics = loop.add("x = f(q), x' = J q'", TaskKinematics(model, PLANE_TASK))
    servo = loop.add("servo F' = x''_d - k'_v e' - k'_p e (7.85)",
                     TaskSpaceServo(PLANE_TASK, omega=omega, zeta=zeta))
    decoupling = loop.add("F = Lambda^ F' + mu^ + p^, tau = J^T F (7.83)",
                          OperationalSpaceDecoupling(model, PLANE_TASK, torque_limits=None))
    connect_task_space_servo(loop.builder, plant, source, kinematics, servo, decoupling)
    loop.connect(decoupling.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), ["q1", "q2", "q1dot", "q2dot"])
    loop.log("desired", source.get_output_port_X_WE_desired(),
             ["qw", "qx", "qy", "qz", "x", "y", "z"])
    loop.log("tau", decoupling.get_output_port_generalized_force(), ["tau1", "tau2"])
    return loop.build(plant, path=path, p0=p0)


def build_seven_dof(duration, posture_swing, *, with_replay=False):
    """The 7-DOF circle with the orientation held: (ControlLoop, Replay or None)."""
    loop = LoopBuilder("Fig 7.21 operational space control, 7-DOF arm")
    if with_replay:
        plant, scene_graph, _ = add_model_to_builder(loop.builder, "iiwa14")
    else:
        plant, _ = make_plant("iiwa14")
        loop.add("plant", plant)
    model, _ = make_plant("iiwa14")
    X0 = frame_pose(model, IIWA_Q0)
    path = circle(X0.translation() + [0.0, -0.08, 0.0], 0.08, period=1.0, duration=duration,
                  axes=((0, 1, 0), (0, 0, 1)), ramp_time=0.3)
    source = loop.add("x_d(t): circle, orientation held", TaskTrajectorySource(path, X0.rotation()))
    osc = loop.add("operational space controller (7.83, 7.85)",
                   OperationalSpaceController(model, OperationalTask.pose(), omega=25.0, zeta=0.9,
                                              posture=IIWA_Q0, posture_omega=6.0,
                                              torque_limits=None))
    t = np.linspace(0.0, duration, max(int(12 * duration), 4) + 1)
    swing = IIWA_Q0[:, None] + np.outer([posture_swing, 0, posture_swing, 0, 0, 0, 0],
                                        np.sin(2 * np.pi * t / duration))
    posture = loop.add("posture q_0(t)",
                       TrajectorySource(PiecewisePolynomial.CubicShapePreserving(t, swing)))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(posture.get_output_port(), osc.get_input_port_desired_posture())
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.01)
    loop.log("task_error", osc.get_output_port_task_error(),
             [f"e_{a}" for a in osc.task.labels] + [f"edot_{a}" for a in osc.task.labels],
             publish_period=0.01)
    replay = Replay(loop.builder, scene_graph) if with_replay else None
    return loop.build(plant), replay


def _design(omega, zeta):
    """The two-link task's per-axis (omega, zeta) from the options, checked.

    x at omega (default 8 rad/s), z at :data:`OMEGA_RATIO` times it; zeta (default 0.5) on both.
    """
    return omega_option(omega, 8.0) * OMEGA_RATIO, zeta_option(zeta, 0.5) * np.ones(2)


def _mass_scale(mass_scale) -> float:
    """The two-link control model's mass scale: the option, checked, or 1 (the exact model)."""
    return 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale)


def diagram(omega=None, zeta=None, mass_scale=None):
    """The Diagram of Fig 7.21 on the vertical two-link arm, not simulated.

    ``omega``, ``zeta``, ``mass_scale`` as in :func:`run`.
    """
    return build_two_link(*_design(omega, zeta), _mass_scale(mass_scale)).diagram


def singular_pass(r0=0.01):
    """The horizontal two-link arm driven out to x = 2 m (stretched, q2 = 0) and back."""
    loop = LoopBuilder("two-link arm through its stretched singularity")
    plant, _ = make_plant("two_link_arm", plane="horizontal")
    model, _ = make_plant("two_link_arm", plane="horizontal")
    loop.add("plant", plant)
    t = np.linspace(0.0, 2.0, 81)
    points = np.vstack([1.2 + 0.8 * np.sin(np.pi * t / 2) ** 2, 0 * t, 0 * t])
    path = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        t, points, np.zeros((3, 1)), np.zeros((3, 1)))
    source = loop.add("x_d(t)", TaskTrajectorySource(path))
    osc = loop.add("operational space controller",
                   OperationalSpaceController(model, OperationalTask(axes=("x", "y")), omega=8.0,
                                              singularity_threshold=r0, torque_limits=None,
                                              singularity_handling=None))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port())
    loop.log("tau", osc.get_output_port_generalized_force(), ["tau1", "tau2"])
    result = loop.build(plant).simulate(
        2.0, positions=[-math.acos(0.6), 2 * math.acos(0.6)], velocities=[0.0, 0.0],
        accuracy=1e-6, max_step=2e-3)
    return result


def _closed_form(t, e0, de0, kp, kv):
    """e(t) of e'' + kv e' + kp e = 0 (any damping)."""
    a = kv / 2.0
    disc = complex(kp - a * a)
    wd = np.sqrt(disc)
    if abs(wd) < 1e-12:
        return np.exp(-a * t) * (e0 + (de0 + a * e0) * t)
    return np.real(np.exp(-a * t) * (e0 * np.cos(wd * t) + (de0 + a * e0) / wd * np.sin(wd * t)))


def _tip_bias(q, qdot):
    """J'(q) q' of the two-link tip (its acceleration at q'' = 0), in closed form [m/s^2]."""
    arm = TwoLinkParams()  # the two_link_arm model's, as two_link_position's default
    l1, l2 = arm.l1, arm.l2
    w1, w12 = qdot[0], qdot[0] + qdot[1]
    return -np.array([l1 * math.cos(q[0]) * w1**2 + l2 * math.cos(q[0] + q[1]) * w12**2,
                      l1 * math.sin(q[0]) * w1**2 + l2 * math.sin(q[0] + q[1]) * w12**2])


def mass_error_motion(t, path, q0, kp, kv, mass_scale):
    """q(t) of the two-link loop whose model is s times the arm: the solution of (7.65) in the task.

    With M^ = s M (so Lambda^ = s Lambda, mu^ = s mu, p^ = s p) the command is s times the exact
    one, tau = s [M J^-1 (F' - J' q') + v + g] with F' = x''_d - k'_v e' - k'_p e (7.85), and
    M q'' + v + g = tau gives q'' = s J^-1 (F' - J' q') + (s - 1) M^-1 (v + g), integrated here
    with scipy from the closed-form M, v, g (7.53) and J.

    Args:
        t: Times at which q is wanted [s], increasing from 0.
        path: The 3 x 1 task path x_d(t) (world x, y, z; the arm's plane is x-z).
        q0: Joint angles at rest at t = 0 [rad].
        kp: Per-axis k'_p [1/s^2].
        kv: Per-axis k'_v [1/s].
        mass_scale: s.

    Returns:
        The joint angles, one row per time.
    """
    rows = [0, 2]
    velocity, acceleration = path.derivative(1), path.derivative(2)

    def rate(time, y):
        q, w = y[:2], y[2:]
        terms = two_link_terms(q, w)
        J = two_link_jacobian(q)
        e = two_link_position(q) - path.value(time).ravel()[rows]
        de = J @ w - velocity.value(time).ravel()[rows]
        f_prime = acceleration.value(time).ravel()[rows] - kv * de - kp * e
        qdd = (mass_scale * np.linalg.solve(J, f_prime - _tip_bias(q, w))
               + (mass_scale - 1.0) * np.linalg.solve(terms.M, terms.v + terms.g))
        return np.concatenate([w, qdd])

    t = np.asarray(t, dtype=float)
    marks = [0.0] + [b for b in (path.end_time(),) if 0.0 < b < t[-1]] + [float(t[-1])]
    y, q = np.concatenate([q0, [0.0, 0.0]]), np.empty((t.size, 2))
    for a, b in zip(marks[:-1], marks[1:]):
        part = solve_ivp(rate, (a, b), y, dense_output=True, rtol=1e-11, atol=1e-13)
        inside = (t >= a) & (t <= b)
        q[inside] = part.sol(t[inside]).T[:, :2]
        y = part.y[:, -1]
    return q


def run(duration=None, omega=None, zeta=None, mass_scale=None) -> FigureRun:
    """Simulates Fig 7.21 on the two-link and 7-DOF arms and compares with (7.84, 7.85).

    Args:
        duration: Simulated time of the two-link runs and the 7-DOF circle [s] (default 2).
        omega: Task-space frequency of the x axis [rad/s] (default 8; z gets 1.5 omega).
        zeta: Task-space damping ratio (default 0.5).
        mass_scale: s, the two-link control model's masses and inertias over the arm's (default
            1, the exact model).  With s != 1 the task axes are no longer unit masses: both
            two-link runs are compared with :func:`mass_error_motion`, the solution of (7.65)
            in the task, and the poles (no equilibrium at the start under gravity) are not.
            The 7-DOF runs keep the exact model.

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta.

    Example:
        >>> run(mass_scale=1.2).notes["mass_scale"]  # doctest: +SKIP
        1.2
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    scale = _mass_scale(mass_scale)
    kp, kv = unit_mass_gains(omega, zeta)  # (7.27, 7.28)
    loop = build_two_link(omega, zeta, scale)
    p0 = loop.info["p0"]
    results, comparisons = {}, []

    exact = scale == 1.0
    path = loop.info["path"]
    # Off the line: each axis's error against its own closed form (or, with a mass error,
    # against the solution of (7.65) in the task).
    q_off = Q_START + INITIAL_ERROR_Q
    off = loop.simulate(duration, positions=q_off, velocities=[0.0, 0.0], **PRECISE)
    results["initial_error"] = off
    t = off["state"].time
    x = np.array([two_link_position(q) for q in off["state"].values[:, :2]])
    xd = off["desired"].values[:, [4, 6]]
    e0 = two_link_position(q_off) - p0
    if exact:
        predicted = np.column_stack([_closed_form(t, e0[i], 0.0, kp[i], kv[i]) for i in range(2)])
        law, equations = "closed form of e'' + k'_v e' + k'_p e = 0", "7.84, 7.85"
    else:
        q_pred = mass_error_motion(t, path, q_off, kp, kv, scale)
        predicted = np.array([two_link_position(q) for q in q_pred]) - xd
        law, equations = f"(7.65) in the task, M^ = {scale:g} M", "7.65, 7.83"
    for i, axis in enumerate(("x", "z")):
        comparisons.append(Comparison(
            f"max |e_{axis} - {law}| [m]", 0.0,
            float(np.max(np.abs(x[:, i] - xd[:, i] - predicted[:, i]))), 1e-6, "=", equations))

    # On the line: the straight path (left by the amount (7.65) predicts under a mass error).
    on = loop.simulate(duration, positions=Q_START, velocities=[0.0, 0.0], **PRECISE)
    results["straight_line"] = on
    x_on = np.array([two_link_position(q) for q in on["state"].values[:, :2]])
    x_end = on["desired"].values[-1, [4, 6]]  # the line's end once the move is over
    x_pred = x_on if exact else np.array(
        [two_link_position(q) for q in mass_error_motion(on["state"].time, path, Q_START, kp, kv,
                                                         scale)])
    u = (P_END - p0) / np.linalg.norm(P_END - p0)
    normal = np.array([-u[1], u[0]])
    off_line = (x_on - p0) @ normal
    comparisons.append(Comparison(
        "max distance of the end effector from the straight line [m]",
        0.0 if exact else float(np.max(np.abs((x_pred - p0) @ normal))),
        float(np.max(np.abs(off_line))), 1e-6, "=", equations))
    comparisons.append(Comparison(
        "|x(T) - x_d(T)| [m]", 0.0 if exact else float(np.linalg.norm(x_pred[-1] - x_end)),
        float(np.linalg.norm(x_on[-1] - x_end)), 1e-6, "=", "7.85" if exact else equations))

    designed = design_poles(omega, zeta)
    poles = None
    if exact:  # under a mass error gravity leaves the start out of equilibrium: no poles there
        context = loop.create_context(positions=Q_START, velocities=[0.0, 0.0])
        A = Linearize(loop.diagram, context, equilibrium_check_tolerance=1e-9).A()
        poles = np.sort_complex(np.linalg.eigvals(A))
        # Characteristic polynomials rather than roots: a repeated (critically damped) pole is
        # only found to sqrt(rounding) by an eigenvalue solver, its polynomial to rounding.
        char = np.poly(A)
        char_designed = np.polymul([1.0, kv[0], kp[0]], [1.0, kv[1], kp[1]])
        comparisons.append(Comparison(
            "max relative difference, det(sI - A) of Linearize(closed loop) and of the design",
            0.0, float(np.max(np.abs(char - char_designed) / np.abs(char_designed))), 1e-9, "=",
            "7.27, 7.28"))

    # 7-DOF: the circle, with a held and with a swinging posture target.
    runs7 = {}
    for swing in (0.0, 0.8):
        loop7, replay = build_seven_dof(duration, swing, with_replay=swing > 0.0)
        simulate = lambda: loop7.simulate(  # noqa: E731
            duration, positions=IIWA_Q0 + IIWA_OFFSET, velocities=np.zeros(7),
            integrator="runge_kutta5", accuracy=1e-10, max_step=1e-2)
        if replay is None:
            runs7[swing] = simulate()
        else:
            with replay.recording():
                runs7[swing] = simulate()
            html = replay.html
    results["seven_dof_held_posture"], results["seven_dof_swinging_posture"] = runs7[0.0], runs7[0.8]
    ea, eb = runs7[0.0]["task_error"].values, runs7[0.8]["task_error"].values
    te = runs7[0.0]["task_error"].time
    comparisons.append(Comparison("7-DOF: max |task error, swinging posture - held posture|",
                                  0.0, float(np.max(np.abs(ea - eb))), 1e-6, "=", "7.83 (N^T)"))
    qa, qb = runs7[0.0]["state"].values[:, :7], runs7[0.8]["state"].values[:, :7]
    comparisons.append(Comparison("7-DOF: max |q, swinging - held| (the posture task acts) [rad]",
                                  0.05, float(np.max(np.abs(qa - qb))), 0.0, ">", "7.83 (N^T)"))
    # Its translational axes are unit masses too: e'' + k'_v e' + k'_p e = 0 from the offset.
    osc7 = loop7.system("operational space controller (7.83, 7.85)")
    kp7, kv7 = osc7.gains
    e7 = np.column_stack([_closed_form(te, ea[0, 3 + i], 0.0, kp7[3 + i], kv7[3 + i])
                          for i in range(3)])
    comparisons.append(Comparison("7-DOF: max |e_xyz - closed form of e'' + k'_v e' + k'_p e = 0| [m]",
                                  0.0, float(np.max(np.abs(ea[:, 3:6] - e7))), 1e-6, "=",
                                  "7.84, 7.85"))
    late = te > 0.5 * duration
    comparisons.append(Comparison("7-DOF: max |pose error| on the circle, second half [m, rad]",
                                  0.0, float(np.max(np.abs(ea[late, :6]))), 1e-4, "=", "7.85"))

    # Through the stretched singularity.
    singular = singular_pass()
    results["singular_pass"] = singular
    q2 = singular["state"].values[:, 1]
    tau = singular["tau"].values
    away = np.abs(q2) > 0.3
    ratio = float(np.max(np.abs(tau)) / np.max(np.abs(tau[away])))
    comparisons.append(Comparison("through q2 = 0: peak |tau| / peak |tau| with |q2| > 0.3", 1.5,
                                  ratio, 0.0, "<", "7.79 (regularized)"))

    def plot(fig):
        ax = fig.add_subplot(2, 2, 1)
        for i, axis in enumerate(("x", "z")):
            plot_simulated(ax, t, x[:, i] - xd[:, i],
                           f"e_{axis}: k'_p = {kp[i]:.3g}, k'_v = {kv[i]:.3g}")
            plot_prediction(ax, t, predicted[:, i], f"{law} ({equations})" if i == 0 else "_")
        finish_axes(ax, "task error e [m]", fontsize=7,
                    title="decoupled unit-mass axes" if exact else f"model M^ = {scale:g} M")
        ax = fig.add_subplot(2, 2, 2)
        plot_simulated(ax, x_on[:, 0], x_on[:, 1], "end effector, started on the line")
        plot_simulated(ax, x[:, 0], x[:, 1], "end effector, started off the line", alpha=0.7)
        plot_prediction(ax, [p0[0], P_END[0]], [p0[1], P_END[1]], "straight line x_d")
        ax.set_aspect("equal", adjustable="datalim")
        finish_axes(ax, "z [m]", xlabel="x [m]", fontsize=7, title="two-link arm, vertical plane")
        ax = fig.add_subplot(2, 2, 3)
        for j, label in enumerate(runs7[0.0]["task_error"].labels[:6]):
            ax.plot(te, ea[:, j], linewidth=1.4, label=label)
        for j in range(6):
            plot_prediction(ax, te, eb[:, j], "swinging posture" if j == 0 else "_", linewidth=0.8)
        finish_axes(ax, "7-DOF pose error [m, rad]", fontsize=6, ncol=2,
                    title="circle, orientation held; posture changes")
        ax = fig.add_subplot(2, 2, 4)
        ax.plot(designed.real, designed.imag, "o", markersize=10, markerfacecolor="none",
                color="black", label="design -zeta omega +- i omega sqrt(1 - zeta^2)")
        if poles is not None:
            ax.plot(poles.real, poles.imag, "x", color="C0", markersize=8,
                    label="Linearize(closed loop)")
        ax.axvline(0.0, color="gray", linewidth=0.6)
        finish_axes(ax, "Im s [rad/s]", xlabel="Re s [rad/s]", fontsize=7, loc="center left",
                    title="closed-loop poles (two-link)" if exact
                    else "designed poles (a mass error: not linearized)")

    notes = dict(omega=omega.tolist(), zeta=zeta.tolist(), kp=kp.tolist(), kv=kv.tolist(),
                 q_start=Q_START.tolist(), p_end=P_END.tolist(), t_move=T_MOVE,
                 iiwa_q0=IIWA_Q0.tolist(), mass_scale=scale,
                 poles=[] if poles is None else [str(p) for p in poles],
                 singular_torque_ratio=ratio)
    return FigureRun(diagram=loop.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=notes, attachments={REPLAY_FILE: html})


FIGURE = register(Figure(
    name="fig7_21", number="7.21", title="Operational space dynamic control",
    section="7.7",
    equations=("7.65", "7.75", "7.76", "7.79", "7.81", "7.82", "7.83", "7.84", "7.85"),
    run=run, options=("omega", "zeta", "mass_scale"), default_duration=2.0, min_duration=1.2,
    diagram=diagram, ranges=(("mass_scale", 0.5, 2.0),),
    blocks=("x_d, x'_d, x''_d (straight line)", "servo F' = x''_d - k'_v e' - k'_p e (7.85)",
            "F = Lambda^ F' + mu^ + p^, tau = J^T F (7.83)", "plant", "x = f(q), x' = J q'")))
