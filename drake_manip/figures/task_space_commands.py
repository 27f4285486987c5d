# Fig 7.3 and 7.4: end-effector commands through inverse kinematics and resolved motion rate control (7.1, 7.2).
"""Task transformation (section 7.1, Fig 7.3 and 7.4).

The two-link arm (vertical plane, gravity) moves its end effector along a
straight line; the line is given in the task space, x_d(t), and turned into
joint commands q_d(t) for a joint servo (the computed-torque controller of
Fig 7.19 with a perfect model) in three ways:

- Fig 7.3, inverse kinematics: Drake's ``InverseKinematics`` solves
  f(q_d) = x_d at 100 Hz (:class:`~drake_manip.control.task_transformation.InverseKinematicsTransformation`);
- Fig 7.4, resolved motion rate control: q_d = q + J^-1(q) (x_d - f(q))
  (7.1, 7.2), damped near singularities
  (:class:`~drake_manip.control.task_transformation.ResolvedMotionRateTransformation`);
- Drake's ``DifferentialInverseKinematicsIntegrator`` at 100 Hz, its joint
  positions differentiated by Drake's ``StateInterpolatorWithDiscreteDerivative``.

Each method's path error is the largest distance of the end effector from the
line (from the logged joint angles through the closed-form f(q) of the arm).
Fig 7.4 also drives resolved motion rate control through the stretched-out,
singular configuration: with damping the commands stay bounded.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsIntegrator,
    DifferentialInverseKinematicsParameters,
)
from pydrake.systems.primitives import Demultiplexer, StateInterpolatorWithDiscreteDerivative
from pydrake.trajectories import PiecewisePolynomial

from .._checks import check_period
from ..control.computed_torque import ComputedTorqueController
from ..robots.models import END_EFFECTOR_FRAME, make_plant
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.simulation import LoopBuilder
from ..control.task_transformation import (
    InverseKinematicsTransformation,
    PositionToPose,
    ResolvedMotionRateTransformation,
)
from ..loops import straight_line
from ..loops.trajectories import DesiredTrajectorySource
from ..design.two_link import two_link_jacobian, two_link_position
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default, omega_option, zeta_option

__all__ = ["FIGURE_7_3", "FIGURE_7_4", "METHODS", "build_task_loop", "diagram_7_3", "diagram_7_4",
           "dls_gain_bound", "path_error", "run_7_3", "run_7_4", "simulate_task_loop",
           "singular_commands", "singular_line"]

METHODS = ("inverse_kinematics", "resolved_rate", "drake_diff_ik")
"""Task transformations :func:`build_task_loop` builds."""

AXES = (0, 2)  # the vertical arm moves in the world x-z plane
Q_START = np.array([-0.2, 1.6])
P_END = np.array([1.5, 0.9])  # (x, z) [m]
T_MOVE = 2.0
PERIOD = 0.01
PATH_TOLERANCE = 2e-3  # [m]: the joint servo tracks q_d with a lag (no q''_d feed-forward)
PRECISE = dict(integrator="runge_kutta3", accuracy=1e-8)


def _world(p_plane):
    """(x, z) in the arm's plane to world (x, 0, z)."""
    return np.array([p_plane[0], 0.0, p_plane[1]])


def path_error(points, p0, p1) -> np.ndarray:
    """Distance of each point (rows) from the segment p0-p1."""
    points = np.atleast_2d(points)
    d = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
    s = np.clip((points - p0) @ d / (d @ d), 0.0, 1.0)
    return np.linalg.norm(points - (p0 + s[:, None] * d), axis=1)


def build_task_loop(method: str, path: PiecewisePolynomial, *, q_start=Q_START, omega=20.0,
                    zeta=1.0, damping=0.1, singularity_threshold=0.1, sampling_period=PERIOD,
                    plant_params=None, name=None):
    """x_d(t) -> task transformation -> q_d -> computed-torque joint servo -> two-link arm.

    Args:
        method: One of :data:`METHODS`.
        path: The end-effector path p_WE_d(t), a 3 x 1 ``PiecewisePolynomial``.
        q_start: The arm's starting configuration (picks the IK branch and
            starts Drake's integrator).
        omega, zeta: The joint servo's design (7.27, 7.28).
        damping, singularity_threshold: Resolved-rate damping (scale-free).
        sampling_period: Period of the inverse-kinematics solves and of
            Drake's integrator [s] (resolved rate runs continuously).
        plant_params: Overrides of ``two_link_arm``'s parameters.
        name: The Diagram's name.

    Returns:
        The ControlLoop; logs ``state`` (q1, q2, v1, v2), ``desired``
        (q1_d, q2_d, v1_d, v2_d) and ``task_desired`` (x_d, y_d, z_d).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    params = dict(plant_params or {})
    plant, loaded = make_plant("two_link_arm", **params)
    model, _ = make_plant("two_link_arm", **params)
    frame_E = model.GetFrameByName(END_EFFECTOR_FRAME)
    titles = dict(inverse_kinematics="Fig 7.3 control with inverse kinematics",
                  resolved_rate="Fig 7.4 resolved motion rate control",
                  drake_diff_ik="Drake's DifferentialInverseKinematicsIntegrator")
    loop = LoopBuilder(name or titles[method])
    loop.add("plant", plant)
    source = loop.add("x_d(t) straight line", DesiredTrajectorySource(path))
    split = loop.add("p_d, v_d", Demultiplexer([3, 3]))
    loop.connect(source.get_output_port_desired_state(), split.get_input_port())
    p_d, v_d = split.get_output_port(0), split.get_output_port(1)
    state = plant.get_state_output_port()
    if method == "inverse_kinematics":
        transform = loop.add("inverse kinematics f(q_d) = x_d", InverseKinematicsTransformation(
            model, frame_E, axes=AXES, sampling_period=sampling_period, initial_positions=q_start))
        loop.connect(p_d, transform.get_input_port_p_WE_desired())
        loop.connect(v_d, transform.get_input_port_v_WE_desired())
        joint_desired = transform.get_output_port_desired_state()
    elif method == "resolved_rate":
        transform = loop.add("q_d = q + J^-1 (x_d - f(q)) (7.1, 7.2)",
                             ResolvedMotionRateTransformation(
                                 model, frame_E, axes=AXES, damping=damping,
                                 singularity_threshold=singularity_threshold))
        loop.connect(state, transform.get_input_port_estimated_state())
        loop.connect(p_d, transform.get_input_port_p_WE_desired())
        loop.connect(v_d, transform.get_input_port_v_WE_desired())
        joint_desired = transform.get_output_port_desired_state()
    else:
        parameters = DifferentialInverseKinematicsParameters(2, 2)
        # The flags are in frame E, whose z axis is the joints' axis: the arm's plane is x_E, y_E.
        parameters.set_end_effector_velocity_flag([False, False, False, True, True, False])
        transform = loop.add("DifferentialInverseKinematicsIntegrator",
                             DifferentialInverseKinematicsIntegrator(
                                 model, frame_E, sampling_period, parameters))
        pose = loop.add("X_WE_d = (I, p_d)", PositionToPose())
        loop.connect(p_d, pose.get_input_port_p_WE())
        loop.connect(pose.get_output_port_X_WE(), transform.GetInputPort("X_AE_desired"))
        rate = loop.add("q_d, dq_d/dt", StateInterpolatorWithDiscreteDerivative(
            2, sampling_period, suppress_initial_transient=True))
        loop.connect(transform.GetOutputPort("joint_positions"), rate.get_input_port())
        joint_desired = rate.get_output_port()
    servo = loop.add("joint servo (computed torque, Fig 7.19)",
                     ComputedTorqueController(model, omega=omega, zeta=zeta))
    loop.connect(state, servo.get_input_port_estimated_state())
    loop.connect(joint_desired, servo.get_input_port_desired_state())
    loop.connect(servo.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", state, ("q1", "q2", "v1", "v2"), publish_period=1e-3)
    loop.log("desired", joint_desired, ("q1_d", "q2_d", "v1_d", "v2_d"), publish_period=1e-3)
    loop.log("task_desired", p_d, ("x_d", "y_d", "z_d"), publish_period=1e-3)
    return loop.build(plant, method=method, transform=transform, params=loaded.params,
                      q_start=np.asarray(q_start, dtype=float), path=path)


def simulate_task_loop(loop, duration):
    """Simulates a :func:`build_task_loop` loop from rest at its starting configuration.

    Returns:
        ``(result, context)``: the logs and the simulated root Context.
    """
    context = loop.create_context(positions=loop.info["q_start"])
    if loop.info["method"] == "drake_diff_ik":
        transform = loop.info["transform"]
        transform.SetPositions(transform.GetMyMutableContextFromRoot(context), loop.info["q_start"])
    return loop.simulate(duration, context=context, **PRECISE), context


def _plane(result, params, signal="state"):
    """End-effector (x, z) of the logged joint angles, through the closed-form f(q)."""
    q = result[signal].values[:, :2]
    return np.array([two_link_position(qk, params) for qk in q])


def _start_and_end(params):
    p0 = two_link_position(Q_START, params)
    return p0, P_END


def _draw_arm(ax, q, params, label):
    elbow = params.l1 * np.array([math.cos(q[0]), math.sin(q[0])])
    tip = two_link_position(q, params)
    ax.plot([0.0, elbow[0], tip[0]], [0.0, elbow[1], tip[1]], "o-", color="gray", alpha=0.6,
            linewidth=1.0, markersize=3, label=label)


def _design(omega, zeta):
    """The joint servo's options omega [rad/s] and zeta, checked, or 20 rad/s and 1."""
    return omega_option(omega, 20.0), zeta_option(zeta, 1.0)


def _line():
    """The figures' straight line: ``(params, p0, p1, path)``, p0 and p1 in the arm's plane."""
    params = make_plant("two_link_arm")[1].params
    p0, p1 = _start_and_end(params)
    return params, p0, p1, straight_line(0.0, T_MOVE, _world(p0), _world(p1))


def _period(period, owner="fig7_03"):
    """The transformations' sampling period [s]: the option, checked, or :data:`PERIOD`."""
    return PERIOD if period is None else check_period("period", period, owner=owner)


def diagram_7_3(omega=None, zeta=None, period=None):
    """The Diagram of control with inverse kinematics along the straight line, not simulated.

    ``omega``, ``zeta``, ``period`` as in :func:`run_7_3`.
    """
    omega, zeta = _design(omega, zeta)
    return build_task_loop("inverse_kinematics", _line()[3], omega=omega, zeta=zeta,
                           sampling_period=_period(period)).diagram


def diagram_7_4(omega=None, zeta=None, period=None):
    """The Diagram of resolved motion rate control along the straight line, not simulated.

    ``omega``, ``zeta``, ``period`` as in :func:`run_7_4` (resolved rate itself is continuous).
    """
    omega, zeta = _design(omega, zeta)
    _period(period, "fig7_04")
    return build_task_loop("resolved_rate", _line()[3], omega=omega, zeta=zeta).diagram


def run_7_3(duration=None, omega=None, zeta=None, period=None) -> FigureRun:
    """Control with inverse kinematics (Fig 7.3): a straight end-effector line.

    Args:
        duration: Simulated time [s] (default 3).
        omega: The joint servo's natural frequency [rad/s] (default 20).
        zeta: The joint servo's damping ratio (default 1).
        period: The sampling period T of the inverse-kinematics solves [s] (default 0.01):
            q_d is held between samples, so f(q_d) = x_d holds at each sample instant.  The
            option's range, 0.04 to 0.2 s, is where the path stays within 2 mm of the line and
            every solve succeeds (some shorter periods count failed solves once the goal stops).

    Raises:
        ValueError: A non-positive duration or omega, a negative zeta, a period below
            :data:`~drake_manip._checks.MIN_PERIOD`.

    Example:
        >>> run_7_3(period=0.02).notes["sampling_period"]  # doctest: +SKIP
        0.02
    """
    duration = duration_or_default(duration, FIGURE_7_3.default_duration)
    omega, zeta = _design(omega, zeta)
    period = _period(period)
    params, p0, p1, path = _line()
    loop = build_task_loop("inverse_kinematics", path, omega=omega, zeta=zeta,
                           sampling_period=period)
    result, context = simulate_task_loop(loop, duration)
    commanded = _plane(result, params, "desired")
    actual = _plane(result, params)
    t = result["state"].time
    # The inverse kinematics holds q_d from each sample to the next: compare with x_d there.
    # A log instant within rounding of a sample instant may show either side of that sample's
    # update: those are left out, every other one holds the last sample's q_d.
    phase = t / period - np.round(t / period)
    clear = np.abs(phase) > 1e-6
    held = np.floor(t[clear] / period) * period
    x_held = np.array([path.value(min(tk, T_MOVE)).ravel()[list(AXES)] for tk in held])
    ik = loop.info["transform"]
    failures = ik.failures(ik.GetMyContextFromRoot(context))
    comparisons = [
        Comparison("commanded: max |f(q_d) - x_d| at the samples [m]", 0.0,
                   float(np.max(np.linalg.norm(commanded[clear] - x_held, axis=1))), 1e-6, "=",
                   "Fig 7.3"),
        Comparison("end effector: max distance from the straight line (within 2 mm) [m]", 0.0,
                   float(np.max(path_error(actual, p0, p1))), PATH_TOLERANCE, "=", "Fig 7.3"),
        Comparison("end effector at the end: |f(q(T)) - x_goal| [m]", 0.0,
                   float(np.linalg.norm(actual[-1] - p1)), 1e-6, "=", "Fig 7.3"),
        Comparison("inverse-kinematics samples without a solution", 0.0, float(failures), 0.0, "=",
                   "Fig 7.3"),
    ]

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        for k, label in ((0, "arm at the start"), (-1, "arm at the end")):
            _draw_arm(ax, result["state"].values[k, :2], params, label)
        ax.plot(actual[:, 0], actual[:, 1], label="end effector f(q)", linewidth=1.8)
        plot_prediction(ax, [p0[0], p1[0]], [p0[1], p1[1]], "straight line x_d")
        ax.set_aspect("equal")
        finish_axes(ax, "z [m]", xlabel="x [m]", fontsize=7, title="end-effector path")
        ax = fig.add_subplot(1, 2, 2)
        plot_simulated(ax, t, 1e3 * path_error(actual, p0, p1), "end effector")
        plot_simulated(ax, t, 1e3 * path_error(commanded, p0, p1), "commanded f(q_d)", alpha=0.7)
        finish_axes(ax, "distance from the line [mm]", fontsize=7, title="path error")

    return FigureRun(diagram=loop.diagram, results=dict(inverse_kinematics=result),
                     comparisons=comparisons, plot=plot,
                     notes=dict(omega=omega, zeta=zeta, q_start=Q_START, p_start=p0, p_end=p1,
                                t_move=T_MOVE, sampling_period=period, **PRECISE,
                                loop_limits={}))  # the period is the outer IK's; the servo is continuous


def _rate_bound_ratio(result, params):
    """max over samples of |f(q_d) - x_d| / ((l1 + 2 l2) |q_d - q|^2 / 2): the Taylor remainder of f (<= 1)."""
    q = result["state"].values[:, :2]
    q_d = result["desired"].values[:, :2]
    x_d = result["task_desired"].values[:, list(AXES)]
    f_d = np.array([two_link_position(qk, params) for qk in q_d])
    dq2 = np.sum((q_d - q) ** 2, axis=1)
    c = 0.5 * (params.l1 + 2 * params.l2)
    mask = dq2 > 1e-12
    if not np.any(mask):
        return 0.0
    return float(np.max(np.linalg.norm(f_d - x_d, axis=1)[mask] / (c * dq2[mask])))


def dls_gain_bound(damping: float, threshold: float, sigma_max: float) -> float:
    """sup over configurations of |J^+ dx| / |dx| for a J whose largest singular value is sigma_max.

    With r = sigma_min / sigma_max the gain of the damped inverse is
    max(r / (r^2 + lambda'^2), 1 / (1 + lambda'^2)) / sigma_max, lambda' = lambda / sigma_max
    (:func:`~drake_manip.control.task_transformation.singularity_damping`); its supremum over r is
    found on a fine grid.
    """
    r = np.linspace(0.0, 1.0, 200001)
    w = np.where(r < threshold, (1.0 - (r / threshold) ** 2) ** 2, 0.0)
    lam = damping * w
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.maximum(np.where(r > 0, r / (r * r + lam * lam), 0.0), 1.0 / (1.0 + lam * lam))
    return float(np.max(g)) / sigma_max


def singular_line(params, *, overreach=1.15, angle=0.3, t_move=1.5):
    """A straight line from inside the workspace out to ``overreach`` times the reach l1 + l2.

    Returns:
        ``(path, q_start)``: the 3 x 1 path and the arm's starting configuration.
    """
    reach = params.l1 + params.l2
    q_start = np.array([angle, 0.9])
    start = two_link_position(q_start, params)
    end = overreach * reach * np.array([math.cos(angle), math.sin(angle)])
    return straight_line(0.0, t_move, _world(start), _world(end)), q_start


def singular_commands(result, params, *, damping, threshold):
    """What resolved rate commanded on a run into the singularity, and what it could have.

    Returns:
        dict with ``damped_peak`` (max |q_d - q| logged), ``bound`` (the damped
        least-squares gain bound :func:`dls_gain_bound` times max |dx|),
        ``undamped_peak`` (max |J^-1 dx| at the same states, J of the closed form),
        and ``final_q2``.
    """
    s = result["state"]
    q = s.values[:, :2]
    dq = np.linalg.norm(result["desired"].values[:, :2] - q, axis=1)
    dx = result["task_desired"].values[:, list(AXES)] - _plane(result, params)
    sigma_max = min(np.linalg.svd(two_link_jacobian(qk, params), compute_uv=False)[0] for qk in q)
    bound = dls_gain_bound(damping, threshold, sigma_max) * float(np.max(np.linalg.norm(dx, axis=1)))
    undamped = []
    for qk, dxk in zip(q, dx):
        try:
            undamped.append(float(np.linalg.norm(np.linalg.solve(two_link_jacobian(qk, params), dxk))))
        except np.linalg.LinAlgError:  # exactly singular: J^-1 does not exist
            undamped.append(float("inf"))
    return dict(damped_peak=float(np.max(dq)), bound=bound, undamped_peak=float(np.max(undamped)),
                final_q2=float(abs(q[-1, 1])))


def run_7_4(duration=None, omega=None, zeta=None, period=None) -> FigureRun:
    """Resolved motion rate control (Fig 7.4) against inverse kinematics and Drake's differential IK.

    Args:
        duration: Simulated time [s] (default 3).
        omega: The joint servo's natural frequency [rad/s] (default 20).
        zeta: The joint servo's damping ratio (default 1).
        period: The sampling period T [s] of the two sampled transformations compared with
            resolved rate (which runs continuously): the inverse-kinematics solves and Drake's
            ``DifferentialInverseKinematicsIntegrator``, whose q_d is differentiated over T
            (default 0.01).  The option's range, 0.002 to 0.02 s, is where Drake's integrator,
            whose path error grows with T, stays within 2 mm of the line.

    Raises:
        ValueError: A non-positive duration or omega, a negative zeta, a period below
            :data:`~drake_manip._checks.MIN_PERIOD`.

    Example:
        >>> run_7_4(period=0.02).notes["sampling_period"]  # doctest: +SKIP
        0.02
    """
    duration = duration_or_default(duration, FIGURE_7_4.default_duration)
    omega, zeta = _design(omega, zeta)
    period = _period(period, "fig7_04")
    params, p0, p1, path = _line()
    results, errors = {}, {}
    loops = {}
    for method in METHODS:
        loops[method] = build_task_loop(method, path, omega=omega, zeta=zeta,
                                        sampling_period=period)
        results[method] = simulate_task_loop(loops[method], duration)[0]
        errors[method] = path_error(_plane(results[method], params), p0, p1)

    # Into the singularity: straight out past the reach of the arm, which ends stretched out.
    singular_path, q_s = singular_line(params)
    singular = build_task_loop("resolved_rate", singular_path, q_start=q_s, omega=omega, zeta=zeta,
                               name="Fig 7.4 resolved rate into the singular configuration")
    results["singular"] = simulate_task_loop(singular, duration)[0]
    check = singular_commands(results["singular"], params, damping=0.1, threshold=0.1)
    comparisons = [
        Comparison("resolved rate: |f(q_d) - x_d| / ((l1 + 2 l2) |dq|^2 / 2), max", 1.0,
                   _rate_bound_ratio(results["resolved_rate"], params), 0.0, "<", "7.1, 7.2"),
    ]
    for method, label in (("inverse_kinematics", "inverse kinematics (Fig 7.3)"),
                          ("resolved_rate", "resolved motion rate (Fig 7.4)"),
                          ("drake_diff_ik", "Drake's DifferentialInverseKinematicsIntegrator")):
        comparisons.append(Comparison(f"path error, {label} (within 2 mm) [m]", 0.0,
                                      float(np.max(errors[method])), PATH_TOLERANCE, "=",
                                      "Fig 7.3, 7.4"))
    comparisons += [
        Comparison("into the singularity: peak |q_d - q| with damping, below the DLS bound [rad]",
                   check["bound"], check["damped_peak"], 0.0, "<", "7.2 (damped)"),
        Comparison("into the singularity: final |q2| (stretched out at the reach) [rad]", 0.02,
                   check["final_q2"], 0.0, "<", "7.2"),
        Comparison("into the singularity: peak |J^-1 dx| undamped at the same states [rad]",
                   check["damped_peak"], check["undamped_peak"], 0.0, ">", "7.2"),
    ]

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        t = results["resolved_rate"]["state"].time
        for method in METHODS:
            plot_simulated(ax, t, 1e3 * errors[method], method.replace("_", " "))
        finish_axes(ax, "distance from the straight line [mm]", fontsize=7,
                    title="end-effector path error")
        ax = fig.add_subplot(1, 2, 2)
        xz = _plane(results["singular"], params)
        task = results["singular"]["task_desired"].values[:, list(AXES)]
        ax.plot(xz[:, 0], xz[:, 1], label="end effector (damped resolved rate)", linewidth=1.8)
        plot_prediction(ax, task[:, 0], task[:, 1], "x_d(t), out of reach")
        circle = np.linspace(-0.6, 1.2, 200)
        reach = params.l1 + params.l2
        ax.plot(reach * np.cos(circle), reach * np.sin(circle), color="gray", linewidth=0.8,
                label="reach l1 + l2")
        ax.set_aspect("equal")
        finish_axes(ax, "z [m]", xlabel="x [m]", fontsize=7, title="into the singularity")

    notes = dict(omega=omega, zeta=zeta, q_start=Q_START, p_start=p0, p_end=p1, t_move=T_MOVE,
                 sampling_period=period, damping=0.1, singularity_threshold=0.1,
                 singular_start=q_s, **PRECISE,
                 loop_limits={})  # the period is the outer IK's; the servo is continuous
    return FigureRun(diagram=loops["resolved_rate"].diagram, results=results,
                     comparisons=comparisons, plot=plot, notes=notes)


FIGURE_7_3 = register(Figure(
    name="fig7_03", number="7.3", title="Control with inverse kinematics",
    section="7.1", equations=(), run=run_7_3, options=("omega", "zeta", "period"),
    default_duration=3.0, min_duration=3.0, diagram=diagram_7_3, ranges=(("period", 0.04, 0.2),),
    blocks=("x_d(t) straight line", "inverse kinematics f(q_d) = x_d",
            "servo tau' = q''_d - k'_v e' - k'_p e (7.67)", "decoupling M^ tau' + v^ + g^ (7.64)",
            "plant")))

FIGURE_7_4 = register(Figure(
    name="fig7_04", number="7.4", title="Resolved motion rate control (linearized kinematics)",
    section="7.1", equations=("7.1", "7.2"), run=run_7_4, options=("omega", "zeta", "period"),
    default_duration=3.0, min_duration=3.0, diagram=diagram_7_4, ranges=(("period", 0.002, 0.02),),
    blocks=("x_d(t) straight line", "q_d = q + J^-1 (x_d - f(q)) (7.1, 7.2)",
            "servo tau' = q''_d - k'_v e' - k'_p e (7.67)", "decoupling M^ tau' + v^ + g^ (7.64)",
            "plant")))
