# Fig 7.28: hybrid position/force control, pressing on a wall while sliding along it.
"""Hybrid position/force control (Fig 7.28, Khatib's unified operational-space formulation).

The vertical two-link arm carries a small spherical tool on a wrist force
sensor and presses it on a rigid wall (the plane x = ``WALL_X``, Drake point
contact on a discrete plant, Coulomb friction mu = ``FRICTION``) with a
chosen normal force F_d while the tool slides down the wall.  The task is
split by the selection of the compliance frame (rows z, x): z under motion
control, x (the wall normal) under force control,

    F = Lambda^ (Omega F') + Omega_bar F_force + mu^ + p^,   tau = J^T F
    F' = z''_d - k'_v e' - k'_p e                                    (7.85)
    F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) dt - k_vf x'

with F_m the wrist sensor's reading (the weld joint's reaction); the selection
S = Omega and S-bar = Omega_bar are blocks of the Diagram between the servos
and the operational-space portion, as the chapter draws them.  Two runs:

- proportional force loop (k_i = 0): the friction's tangential force,
  coupled through the off-diagonal task inertia Lambda_nt, moves the steady
  normal force to the value :func:`~drake_manip.control.hybrid_force.steady_normal_force`
  predicts from Lambda(q) along the path (the tool's radius included);
- with the integral term: the normal force stays within 2 % of F_d while
  sliding.

In both, the tangential error is the steady error of a unit-mass servo under
the friction force (7.40, 7.41), e_t = Lambda_tt^-1 F_c,t / k'_p
(:func:`~drake_manip.control.hybrid_force.steady_tangential_error`); its largest value
over the slide is the bound the figure states.  The wrist sensor is checked
against the plant's contact results (the massless tool passes the contact
wrench to the wrist unchanged).

With the ``mass_scale`` option s the operational-space portion runs on a two-link
model s times the arm (Lambda^ = s Lambda, mu^ = s mu, p^ = s p): the force
rows' Omega_bar F_force is not scaled, so the task dynamics
Lambda x'' + mu + p = F + F_c (7.76) on a rigid wall (x''_n = 0) give, in steady sliding,

    F_m = [(1 + k_f) F_d + (s - 1) d] / (k_f + Lambda_nt Lambda_tt^-1 g_t - g_n),
    d = (mu + p)_n - Lambda_nt Lambda_tt^-1 (mu + p)_t,
    e_t = Lambda_tt^-1 [(s - 1)(mu + p)_t + F_m g_t] / (s k'_p)

for the proportional force loop (F_m = F_d with the integral term, which also
absorbs the model's gravity and bias error on the normal row), with g the
contact's force on the robot per newton of normal force (:func:`predictions`).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource
from pydrake.trajectories import PiecewisePolynomial

from ..robots.force_sensing import ContactForceSensor, WristForceSensor
from ..design import unit_mass_gains
from ..control.hybrid_force import (PORTION_NAME, ForceServo, HybridTask, contact_task_force,
                                    selection_blocks, steady_normal_force, steady_tangential_error)
from ..robots.models import make_control_model, make_plant
from ..control.operational_space import OperationalSpaceDecoupling, operational_space_terms
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..robots.scenes import ContactParams, make_wall_scene
from ..loops.simulation import LoopBuilder
from ..control.task_space import TaskKinematics, TaskSpaceServo
from ..loops.task_trajectories import TaskTrajectorySource
from .._checks import check_positive
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default, omega_option, zeta_option

__all__ = ["FIGURE", "HYBRID_TASK", "build", "diagram", "predictions", "run", "slide", "start_configuration"]

WALL_X = 1.5  # m: the wall's face, normal -x (towards the arm)
TOOL_RADIUS = 0.01  # m
FRICTION = 0.3
CONTACT = ContactParams(stiffness=5e4, dissipation=10.0, friction=FRICTION, time_step=1e-3)
DESIRED_FORCE = 10.0  # N, pushing along +x
KF, KI, KVF = 0.5, 20.0, 200.0  # force loop: -, 1/s, N s/m
INTEGRAL_LIMIT = 0.5 * DESIRED_FORCE / KI  # N s: the integral adds at most F_d / 2 (anti-windup)
OMEGA, ZETA = 20.0, 1.0  # motion servo
Z_START, SPEED = 0.35, -0.25  # m, m/s along the wall
T_PRESS, T_ACCEL, T_CRUISE = 0.5, 0.4, 2.0  # s
MEASURED_SLIDE = 0.1  # s: the shortest stretch of steady sliding a run must contain
GAP = 0.002  # m between tool and wall at t = 0
HYBRID_TASK = HybridTask.surface(normal=[1.0, 0.0, 0.0], tangents=[[0.0, 0.0, 1.0]])
"""Rows (z, x): z motion controlled, x (into the wall) force controlled."""


def slide(*, z_start=Z_START, speed=SPEED, t_press=T_PRESS, t_accel=T_ACCEL, t_cruise=T_CRUISE):
    """The tool centre's path: held at z_start, then a trapezoidal-speed slide down the wall.

    Returns:
        (PiecewisePolynomial of p_WP, (start, end) of the constant-speed part [s]).
    """
    x = WALL_X - TOOL_RADIUS
    t1, t2, t3 = t_press + t_accel, t_press + t_accel + t_cruise, t_press + 2 * t_accel + t_cruise
    d = 0.5 * speed * t_accel
    z = [z_start, z_start + d, z_start + d + speed * t_cruise, z_start + 2 * d + speed * t_cruise]
    v = [0.0, speed, speed, 0.0]
    breaks = [t_press, t1, t2, t3]
    samples = np.array([[x] * 4, [0.0] * 4, z])
    slopes = np.array([[0.0] * 4, [0.0] * 4, v])
    return PiecewisePolynomial.CubicHermite(breaks, samples, slopes), (t1, t2)


def start_configuration(z=Z_START, gap=GAP):
    """q of the (elbow-up) arm with the tool centre at (WALL_X - r - gap, z)."""
    x = WALL_X - TOOL_RADIUS - gap
    c2 = (x * x + z * z - 2.0) / 2.0  # l1 = l2 = 1 m
    q2 = -np.arccos(c2)
    q1 = np.arctan2(z, x) - np.arctan2(np.sin(q2), 1.0 + np.cos(q2))
    return np.array([q1, q2])


def build(*, ki=KI, kf=KF, kvf=KVF, omega=OMEGA, zeta=ZETA, desired_force=DESIRED_FORCE,
          contact=CONTACT, integral_limit=INTEGRAL_LIMIT, mass_scale=1.0):
    """The loop of Fig 7.28, box by box (a ControlLoop).

    Args:
        ki, kf, kvf: The force servo's k_i [1/s], k_f and k_vf [N s/m].
        omega, zeta: The motion servo's frequency [rad/s] and damping ratio (7.27, 7.28).
        desired_force: F_d [N].
        contact: The :class:`~drake_manip.robots.scenes.ContactParams` of tool and wall.
        integral_limit: The anti-windup bound of the force integral [N s].
        mass_scale: s, the operational-space portion's masses over the arm's
            (Lambda^ = s Lambda, mu^ = s mu, p^ = s p; 1: the exact model).

    Returns:
        The ControlLoop; ``info`` holds the true ``model``, the ``control_model``, ``kp``,
        ``kf``, ``ki`` and ``mass_scale``.
    """
    title = "Fig 7.28 hybrid position/force control" + ("" if ki > 0 else " (proportional force loop)")
    loop = LoopBuilder(title)
    scene = make_wall_scene(loop.builder, wall_point=[WALL_X, 0.0, 0.0], wall_normal=[-1.0, 0.0, 0.0],
                            tool_radius=TOOL_RADIUS, contact=contact)
    plant = scene.plant
    plant.set_name("two-link arm, tool and wall (contact)")
    model, _ = make_plant("two_link_arm")
    control_model = (model if mass_scale == 1.0
                     else make_control_model("two_link_arm", mass_scale=mass_scale)[0])
    task = HYBRID_TASK.task
    path, _ = slide()
    source = loop.add("x_d(t): slide along the wall", TaskTrajectorySource(path))
    goal = loop.add("F_d", ConstantVectorSource([desired_force]))
    kinematics = loop.add("x = f(q), x' = J q'", TaskKinematics(model, task))
    servo = loop.add("motion servo F' = x''_d - k'_v e' - k'_p e (7.85)",
                     TaskSpaceServo(task, omega=omega, zeta=zeta))
    force_law = "F_force = F_d - k_f (F_m - F_d)" + (" - k_i int(F_m - F_d)" if ki > 0 else "") + " - k_vf x'"
    force = loop.add(force_law, ForceServo(HYBRID_TASK, kf=kf, ki=ki, kvf=kvf,
                                               integral_limit=integral_limit if ki > 0 else None))
    S, S_bar = (loop.builder.AddSystem(block) for block in selection_blocks(HYBRID_TASK))
    decoupling = loop.add(PORTION_NAME,
                          OperationalSpaceDecoupling(control_model, task,
                                                     force_axes=HYBRID_TASK.force_rows,
                                                     torque_limits=None))
    wrist = loop.add("wrist force sensor F_m", WristForceSensor(plant, scene.wrist))
    contact_sum = loop.add("contact results", ContactForceSensor(plant, scene.tool))
    state = plant.get_state_output_port()
    loop.connect(state, kinematics.get_input_port_estimated_state())
    loop.connect(state, decoupling.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), servo.GetInputPort(name))
    loop.connect(kinematics.get_output_port_X_WE(), servo.get_input_port_X_WE())
    loop.connect(kinematics.get_output_port_V_WE(), servo.get_input_port_V_WE())
    loop.connect(servo.get_output_port_commanded_acceleration(), S.get_input_port())
    loop.connect(S.get_output_port(), decoupling.get_input_port_commanded_acceleration())
    loop.connect(kinematics.get_output_port_V_WE(), force.get_input_port_V_WE())
    loop.connect(goal.get_output_port(), force.get_input_port_desired_force())
    loop.connect(plant.get_reaction_forces_output_port(), wrist.get_input_port_reaction_forces())
    loop.connect(plant.get_body_poses_output_port(), wrist.get_input_port_body_poses())
    loop.connect(plant.get_contact_results_output_port(), contact_sum.get_input_port_contact_results())
    loop.connect(plant.get_body_poses_output_port(), contact_sum.get_input_port_body_poses())
    loop.connect(wrist.get_output_port_F_W(), force.get_input_port_measured_force())
    loop.connect(force.get_output_port_commanded_force(), S_bar.get_input_port())
    loop.connect(S_bar.get_output_port(), decoupling.get_input_port_desired_force())
    loop.connect(decoupling.get_output_port_actuation(), plant.get_actuation_input_port())
    wrench = ["mx", "my", "mz", "fx", "fy", "fz"]
    loop.log("state", state, ["q1", "q2", "q1dot", "q2dot"])
    loop.log("wrist", wrist.get_output_port_F_W(), wrench)
    loop.log("contact", contact_sum.get_output_port_F_W(), wrench)
    loop.log("pose", kinematics.get_output_port_X_WE(), ["qw", "qx", "qy", "qz", "x", "y", "z"])
    loop.log("desired", source.get_output_port_X_WE_desired(), ["qw", "qx", "qy", "qz", "x", "y", "z"])
    kp, _ = unit_mass_gains(omega, zeta)  # (7.27)
    return loop.build(plant, model=model, control_model=control_model, scene=scene, kp=kp, kf=kf,
                      ki=ki, mass_scale=mass_scale)


def predictions(model, q, *, v=None, desired_force=DESIRED_FORCE, kf=KF, kp=OMEGA**2,
                friction=FRICTION, integral=True, sliding_direction=(0.0, 0.0, -1.0), mass_scale=1.0):
    """Steady normal force and tangential error at the states ``q``, ``v`` (one row each).

    The contact's force on the robot per newton of normal force is
    -n - mu v_hat at the contact point p + r n (n = +x into the wall, v_hat
    the sliding direction), carried to the task by
    :func:`~drake_manip.control.hybrid_force.contact_task_force`.  A model s times the
    arm adds (s - 1)(mu + p) to the task force (module docstring): on the force row it
    acts as an extra desired force (s - 1) d / (1 + k_f) of the proportional loop,
    d = (mu + p)_n - Lambda_nt Lambda_tt^-1 (mu + p)_t, and on the motion rows as the
    disturbance (s - 1)(mu + p)_t of a servo whose stiffness is s k'_p.

    Args:
        model: The arm's true model (finalized two-link plant).
        q: Joint positions, one row per state [rad].
        v: Joint velocities, as ``q`` (default zero) [rad/s].
        desired_force: F_d [N].
        kf: The force loop's k_f.
        kp: The motion servo's k'_p [1/s^2].
        friction: The Coulomb coefficient mu of tool and wall.
        integral: The force loop has an integral term (then F_m = F_d).
        sliding_direction: v_hat, the tool's direction of motion along the wall.
        mass_scale: s, the control model's masses over the arm's.

    Returns:
        (F_m, e_t) arrays: F_d with the integral term, else
        :func:`~drake_manip.control.hybrid_force.steady_normal_force`; and
        Lambda_tt^-1 [(s - 1)(mu + p)_t + F_m g_t] / (s k'_p), which is
        :func:`~drake_manip.control.hybrid_force.steady_tangential_error` for s = 1.
    """
    normal = np.array([1.0, 0.0, 0.0])
    direction = np.asarray(sliding_direction, dtype=float)
    task = HYBRID_TASK.task
    n, t = HYBRID_TASK.force_rows[0], list(HYBRID_TASK.motion_rows)
    context = model.CreateDefaultContext()
    frame = model.GetFrameByName("end_effector")
    q = np.atleast_2d(q)
    v = np.zeros_like(q) if v is None else np.atleast_2d(v)
    forces, errors = [], []
    for qi, vi in zip(q, v):
        model.SetPositions(context, qi)
        model.SetVelocities(context, vi)
        p = frame.CalcPoseInWorld(context).translation()
        g = contact_task_force(model, context, task, p + TOOL_RADIUS * normal,
                               -normal - friction * direction)
        terms = operational_space_terms(model, context, task)
        Lambda, bias = terms.Lambda, terms.mu + terms.p
        bias_t = np.linalg.solve(Lambda[np.ix_(t, t)], bias[t])  # Lambda_tt^-1 (mu + p)_t
        extra = (mass_scale - 1.0) * (bias[n] - Lambda[n, t] @ bias_t) / (1.0 + kf)
        F = desired_force if integral else steady_normal_force(desired_force + extra, kf, Lambda,
                                                               HYBRID_TASK, g)
        forces.append(F)
        errors.append((steady_tangential_error(F, Lambda, HYBRID_TASK, g, kp)[0]
                       + (mass_scale - 1.0) * bias_t[0] / kp) / mass_scale)
    return np.array(forces), np.array(errors)


def _mass_scale(mass_scale) -> float:
    """Fig 7.28's ``mass_scale`` (default 1: the exact model), checked."""
    return 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale, owner="fig7_28")


def _window(t, window, settle):
    return (t >= window[0] + settle) & (t <= window[1])


def run(duration=None, omega=None, zeta=None, mass_scale=None) -> FigureRun:
    """Simulates Fig 7.28 with a proportional and a proportional-integral force loop.

    Args:
        duration: Simulated time [s] (default: the slide and 0.3 s at rest).
        omega: Motion servo frequency [rad/s] (default 20).
        zeta: Its damping ratio (default 1).
        mass_scale: s, the operational-space portion's masses over the arm's (default 1).

    Raises:
        ValueError: A duration too short to contain steady sliding, a
            non-positive omega or mass_scale, a negative zeta.

    Example::

        run(mass_scale=1.2).notes["mass_scale"]   # 1.2
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega = omega_option(omega, OMEGA)
    zeta = zeta_option(zeta, ZETA)
    scale = _mass_scale(mass_scale)
    _, window = slide()
    settle = 6.0 / (zeta * omega)  # the servo's transient from the start of the cruise
    measured_from = window[0] + settle
    if duration < measured_from + MEASURED_SLIDE:
        raise ValueError(
            f"duration must be at least {measured_from + MEASURED_SLIDE:.3g} s for {FIGURE.name}: "
            f"the force is measured while the tool slides, from t = {measured_from:.3g} s, "
            f"got {duration:g} s")
    results, comparisons, series = {}, [], {}
    q0 = start_configuration()
    for key, ki in (("proportional", 0.0), ("integral", KI)):
        loop = build(ki=ki, omega=omega, zeta=zeta, mass_scale=scale)
        result = loop.simulate(duration, positions=q0)
        results[key] = result
        if ki > 0:
            main_loop = loop
        t = result["wrist"].time
        Fm = result["wrist"]["fx"]
        e_t = result["pose"]["z"] - result["desired"]["z"]
        q = result["state"].values[:, :2]
        in_window = _window(t, window, settle)
        F_pred, e_steady = predictions(loop.info["model"], q[in_window],
                                       v=result["state"].values[in_window, 2:], kp=loop.info["kp"],
                                       integral=ki > 0, mass_scale=scale)
        # A slowly changing disturbance is followed with the servo's ramp lag k'_v / k'_p.
        e_pred = e_steady - (2.0 * zeta / omega) * np.gradient(e_steady, t[in_window])
        series[key] = dict(t=t, Fm=Fm, e_t=e_t, window=in_window, F_pred=F_pred, e_pred=e_pred,
                           e_steady=e_steady,
                           normal_gap=WALL_X - TOOL_RADIUS - result["pose"]["x"])
        label = "PI force loop" if ki > 0 else "P force loop"
        if in_window.any():
            if ki > 0:
                comparisons.append(Comparison(
                    f"{label}: largest |F_m - F_d| / F_d while sliding", 0.0,
                    float(np.max(np.abs(Fm[in_window] - DESIRED_FORCE)) / DESIRED_FORCE), 0.02, "=",
                    "Fig 7.28"))
            else:
                comparisons.append(Comparison(
                    f"{label}: largest |F_m - F_m,pred| / F_m,pred while sliding", 0.0,
                    float(np.max(np.abs(Fm[in_window] - F_pred) / F_pred)), 0.005, "=",
                    "Fig 7.28, Lambda_nt coupling"))
                comparisons.append(Comparison(
                    f"{label}: mean F_m while sliding [N]", float(np.mean(F_pred)),
                    float(np.mean(Fm[in_window])), 0.005 * float(np.mean(F_pred)), "=",
                    "Fig 7.28, Lambda_nt coupling"))
            bound = float(np.max(np.abs(e_steady)))
            comparisons.append(Comparison(
                f"{label}: largest |e_t - e_t,pred| / max |e_t,pred| while sliding", 0.0,
                float(np.max(np.abs(e_t[in_window] - e_pred))) / bound, 0.01, "=", "7.40, 7.41"))
            if scale == 1.0:
                comparisons.append(Comparison(
                    f"{label}: largest |e_t| while sliding [m], against max Lambda_tt^-1 F_t / k'_p",
                    bound, float(np.max(np.abs(e_t[in_window]))), 0.05 * bound, "=", "7.40, 7.41"))
            else:  # the gravity error can cancel the friction's: the lag is not small against it
                largest = float(np.max(np.abs(e_pred)))
                comparisons.append(Comparison(
                    f"{label}: largest |e_t| while sliding [m], against max |e_t,pred| (s = {scale:g})",
                    largest, float(np.max(np.abs(e_t[in_window]))), 0.05 * largest, "=",
                    "7.40, 7.41"))
        W, C = result["wrist"].values, result["contact"].values
        comparisons.append(Comparison(
            f"{label}: largest |wrist sensor - contact results| / largest |contact force|", 0.0,
            float(np.max(np.abs(W[:, 3:] - C[:, 3:])) / np.max(np.abs(C[:, 3:]))), 1e-3, "=",
            "massless tool"))

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        for key, label in (("proportional", "P force loop"), ("integral", "PI force loop")):
            s = series[key]
            plot_simulated(ax, s["t"], s["Fm"], f"F_m, {label} (wrist sensor)")
            tw = s["t"][s["window"]]
            plot_prediction(ax, tw, s["F_pred"], f"predicted, {label}",
                            **({} if key == "proportional" else dict(color="grey")))
        ax.axhspan(0.98 * DESIRED_FORCE, 1.02 * DESIRED_FORCE, color="green", alpha=0.12,
                   label="F_d +- 2 %")
        ax.set_ylim(0.0, 1.6 * DESIRED_FORCE)
        finish_axes(ax, "normal force F_m [N]", fontsize=7,
                    title="force-controlled row (x); the impact peak is cut" if scale == 1.0
                    else f"force row (x), model {scale:g} x the arm; impact peak cut")
        ax = fig.add_subplot(1, 2, 2)
        for key, label in (("proportional", "P force loop"), ("integral", "PI force loop")):
            s = series[key]
            plot_simulated(ax, s["t"], 1e3 * s["e_t"], f"e_t, {label}")
            tw = s["t"][s["window"]]
            law = ("Lambda_tt^-1 F_t / k'_p" if scale == 1.0
                   else "(s - 1)(mu + p)_t + F_t over s Lambda_tt k'_p")
            plot_prediction(ax, tw, 1e3 * s["e_pred"], f"{law} with lag, {label}",
                            **({} if key == "proportional" else dict(color="grey")))
        finish_axes(ax, "tangential error z - z_d [mm]", fontsize=7,
                    title="motion-controlled row (z)")

    notes = dict(wall_x=WALL_X, tool_radius=TOOL_RADIUS, friction=FRICTION,
                 contact_stiffness=CONTACT.stiffness, contact_dissipation=CONTACT.dissipation,
                 contact_approximation=CONTACT.approximation, time_step=CONTACT.time_step,
                 desired_force=DESIRED_FORCE, kf=KF, ki=KI, kvf=KVF, integral_limit=INTEGRAL_LIMIT,
                 omega=omega, zeta=zeta, mass_scale=scale, start_gap=GAP,
                 sliding_speed=abs(SPEED), steady_window=[window[0] + settle, window[1]],
                 force_measured_by="reaction force of the weld joint 'wrist' (tool on wrist)")
    return FigureRun(diagram=main_loop.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=notes)


def diagram(omega=None, zeta=None, mass_scale=None):
    """The Diagram of Fig 7.28 (the integral force loop), built without simulating it.

    ``omega``, ``zeta``, ``mass_scale`` as in :func:`run`.
    """
    return build(omega=omega_option(omega, OMEGA), zeta=zeta_option(zeta, ZETA),
                 mass_scale=_mass_scale(mass_scale)).diagram


FIGURE = register(Figure(
    name="fig7_28", number="7.28", title="Hybrid position/force control: pressing on a wall while sliding",
    section="7.7", equations=("7.83", "7.85", "7.40", "7.41"),
    run=run, options=("omega", "zeta", "mass_scale"),
    default_duration=2 * T_ACCEL + T_CRUISE + T_PRESS + 0.3,
    min_duration=2 * T_ACCEL + T_CRUISE + T_PRESS + 0.3,
    diagram=diagram, ranges=(("mass_scale", 0.8, 1.25),),
    blocks=("x_d(t): slide along the wall", "F_d",
            "motion servo F' = x''_d - k'_v e' - k'_p e (7.85)",
            "F_force = F_d - k_f (F_m - F_d) - k_i int(F_m - F_d) - k_vf x'",
            "S (Omega)", "S-bar (Omega-bar)", PORTION_NAME,
            "two-link arm, tool and wall (contact)", "wrist force sensor F_m",
            "x = f(q), x' = J q'", "contact results")))
