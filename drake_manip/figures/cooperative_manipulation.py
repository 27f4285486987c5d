# Fig 7.20: two arms moving one object, controlled in the object's operational space (augmented object).
"""Two arms manipulating one object (section 7.7, Fig 7.20).

Two 7-DOF arms (``iiwa14``) stand side by side, 0.9 m apart, and hold a
2 kg bar from above at its two ends: the bar is welded to the left flange
and the right flange closes on it with a weld constraint (SAP, discrete
plant, 1 ms).  :class:`~drake_manip.control.cooperative.CooperativeController`
controls the bar's pose directly: the arms' task inertias at the bar's
frame are added to the bar's (Lambda_+ = Lambda_L + Lambda_left +
Lambda_right), F_+ = Lambda_+ F' + mu_+ + p_+, and the bar's wrench is
shared through the grasp matrix with no internal force.  No joint
coordination is computed anywhere.  Measured against the chapter:

- from an initial pose error (3, -2, 2 cm and 0.1 rad about z) every axis of
  the bar follows its own unit-mass error dynamics e'' + k'_v e' + k'_p e = 0
  (7.84, 7.85): the closed form e0 (1 + omega t) exp(-omega t) per axis, to
  1 % of the largest initial error, the size of the discrete plant's
  first-order time stepping, omega dt = 1 % (the grasp constraint stays
  closed to a micrometre and adds no visible error);
- the left flange's weld carries exactly the left arm's share of the bar's
  wrench (the grasp's reaction force against the controller's share): no
  internal force;
- moved along a straight line (10 cm up, 12 cm back, 8 cm sideways,
  orientation held) it stays on its path to the first-order time stepping's
  dt |x''_d| / omega; this run is written as a Meshcat replay
  (``replay.html``).

With the ``mass_scale`` option s the control models of both arms and of the bar are s
times the true ones (Lambda_+^ = s Lambda_+, p_+^ = s p_+, the Coriolis part of mu_+^
s times the true one, the joint damping exact).  Summed over the arms as above,
Lambda_+ x'' + mu_+ + p_+ = Lambda_+^ F' + mu_+^ + p_+^ ((7.76) under (7.83) with
estimates, as (7.65) in joint space), so

    x'' = s F' + r,   r = Lambda_+^-1 [(mu_+^ - mu_+) + (p_+^ - p_+)],
    e'' + s k'_v e' + s k'_p e = (s - 1) x''_d + r                       (7.84, 7.85)

and at rest e = (s - 1) / (s k'_p) Lambda_+^-1 p_+: the gravity model's error holds the
bar off its goal (above it for s > 1).  Each run's error is compared with that equation
solved along the run (r from the measured states, :func:`model_error_terms`; on the
orientation rows e' is the angular velocity and e the rotation vector,
:func:`model_error_motion`); the grasp no longer carries exactly its share: arm i's own
error, W_i - W^_i = (mu_i^ - mu_i) + (p_i^ - p_i) - Lambda_i r, is an internal wrench.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.primitives import ConstantVectorSource
from scipy.linalg import expm

from ..control.cooperative import CooperatingArm, CooperativeController, GraspedObject, grasping_positions
from ..robots.force_sensing import WristForceSensor
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..output.replay import REPLAY_FILE, Replay
from ..robots.scenes import make_arm_control_model, make_cooperative_scene
from ..loops.simulation import LoopBuilder
from ..control.task_space import pose_error, pose_vector
from ..loops.task_trajectories import TaskTrajectorySource, straight_line
from .._checks import check_positive
from ..control.cooperative import augmented_object_terms
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default, omega_option

__all__ = ["FIGURE", "ARM_NAMES", "bar_model", "build", "closed_form_error", "diagram", "grasp_violation",
           "model_error_motion", "model_error_terms", "run", "setup", "start_context"]

ARM_NAMES = ("left", "right")
BASES = {"left": RigidTransform([0.0, 0.45, 0.0]), "right": RigidTransform([0.0, -0.45, 0.0])}
BAR_SIZE = (0.08, 0.5, 0.08)  # m
BAR = GraspedObject.box(2.0, BAR_SIZE)
X_WO_START = RigidTransform([0.6, 0.0, 0.45])
GRASP_Y = 0.2  # m: the flanges sit on the bar's top, 0.2 m either side of its centre
Q_GUESS = np.array([0.0, 0.6, 0.0, -1.2, 0.0, 1.0, 0.0])
OMEGA = 10.0  # rad/s, critically damped
TIME_STEP = 1e-3
INITIAL_ERROR = np.array([0.0, 0.0, 0.1, 0.03, -0.02, 0.02])  # [e_o; e_p]: rad, m
LIFT = np.array([-0.12, 0.08, 0.10])  # m, the tracking run's displacement
T_MOVE = 1.5  # s


def _grasps():
    R_WE = RotationMatrix.MakeXRotation(np.pi)  # flange z pointing down
    X_EO = {}
    for name, y in zip(ARM_NAMES, (GRASP_Y, -GRASP_Y)):
        X_WE = RigidTransform(R_WE, [0.6, y, X_WO_START.translation()[2] + 0.5 * BAR_SIZE[2]])
        X_EO[name] = X_WE.inverse() @ X_WO_START
    return X_EO


def bar_model(mass_scale=1.0) -> GraspedObject:
    """The controller's model of the bar: mass and inertia ``mass_scale`` times the bar's."""
    return GraspedObject(mass_scale * BAR.mass, mass_scale * np.asarray(BAR.inertia), BAR.com)


def setup(mass_scale=1.0):
    """The arms (:class:`~drake_manip.control.cooperative.CooperatingArm`, control models placed at
    their bases, postures at the grasp) and their joint positions holding the bar at X_WO_START.

    Args:
        mass_scale: s, the control models' masses and inertias over the arms' (1: exact).
    """
    X_EO = _grasps()
    arms, positions = [], {}
    for name in ARM_NAMES:
        model, _ = make_arm_control_model("iiwa14", base_pose=BASES[name], mass_scale=mass_scale)
        q = grasping_positions(CooperatingArm(name, model, X_EO[name]), X_WO_START, Q_GUESS)
        arms.append(CooperatingArm(name, model, X_EO[name], posture=q))
        positions[name] = q
    return arms, positions


def build(desired, *, omega=OMEGA, with_replay=False, time_step=TIME_STEP, arms=None, mass_scale=1.0):
    """The loop of Fig 7.20: (ControlLoop, Replay or None).

    Args:
        desired: A constant pose vector of the bar, or a position PiecewisePolynomial
            (orientation held at X_WO_START's).
        omega: The bar's closed-loop frequency [rad/s].
        with_replay: Record a Meshcat replay.
        time_step: The plant's period [s].
        arms: From :func:`setup` with the same ``mass_scale`` (computed when None).
        mass_scale: s, the controller's models of the arms and the bar over the true ones.
    """
    loop = LoopBuilder("Fig 7.20 two arms moving one object")
    if arms is None:
        arms, _ = setup(mass_scale)
    scene = make_cooperative_scene(loop.builder, base_poses=BASES, X_EO=_grasps(), obj=BAR,
                                   object_size=BAR_SIZE, time_step=time_step)
    plant = scene.plant
    plant.set_name("two arms and the bar (weld + weld constraint)")
    controller = loop.add("object servo F' (7.85), F_+ = Lambda_+ F' + mu_+ + p_+, shares",
                          CooperativeController(arms, bar_model(mass_scale), omega=omega,
                                                torque_limits=None))
    if isinstance(desired, np.ndarray):
        goal = loop.add("x_d (object pose)", ConstantVectorSource(desired))
        loop.connect(goal.get_output_port(), controller.get_input_port_X_WO_desired())
    else:
        source = loop.add("x_d(t) (object path)",
                          TaskTrajectorySource(desired, X_WO_START.rotation()))
        loop.connect(source.get_output_port_X_WE_desired(), controller.get_input_port_X_WO_desired())
        loop.connect(source.get_output_port_V_WE_desired(), controller.get_input_port_V_WO_desired())
        loop.connect(source.get_output_port_A_WE_desired(), controller.get_input_port_A_WO_desired())
        loop.log("desired", source.get_output_port_X_WE_desired(),
                 ["qw", "qx", "qy", "qz", "x", "y", "z"], publish_period=time_step)
    for name in ARM_NAMES:
        instance = scene.arms[name].instance
        loop.connect(plant.get_state_output_port(instance), controller.get_input_port_estimated_state(name))
        loop.connect(controller.get_output_port_actuation(name), plant.get_actuation_input_port(instance))
        loop.log(f"state_{name}", plant.get_state_output_port(instance), publish_period=time_step)
    grasp = loop.add("left grasp force (weld reaction)", WristForceSensor(plant, scene.grasp))
    loop.connect(plant.get_reaction_forces_output_port(), grasp.get_input_port_reaction_forces())
    loop.connect(plant.get_body_poses_output_port(), grasp.get_input_port_body_poses())
    # Logged at the plant's sample times: between them the state is held while x_d(t) moves on
    # (a replay's visualizer adds steps at its own rate).
    labels = ("rx", "ry", "rz", "x", "y", "z")
    loop.log("object_error", controller.get_output_port_object_error(),
             [f"e_{a}" for a in labels] + [f"edot_{a}" for a in labels], publish_period=time_step)
    loop.log("X_WO", controller.get_output_port_X_WO(), ["qw", "qx", "qy", "qz", "x", "y", "z"],
             publish_period=time_step)
    loop.log("grasp_left", grasp.get_output_port_F_W(), ["mx", "my", "mz", "fx", "fy", "fz"],
             publish_period=time_step)
    loop.log("shares", controller.get_output_port_object_wrench_shares(),
             [f"{n}_{c}" for n in ARM_NAMES for c in ("mx", "my", "mz", "fx", "fy", "fz")],
             publish_period=time_step)
    replay = Replay(loop.builder, scene.scene_graph) if with_replay else None
    return loop.build(plant, scene=scene, controller=controller, arms=arms, mass_scale=mass_scale), replay


def start_context(loop, positions):
    """A root Context with both arms holding the bar at X_WO_START, at rest."""
    context = loop.diagram.CreateDefaultContext()
    plant = loop.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    for name in ARM_NAMES:
        plant.SetPositions(plant_context, loop.info["scene"].arms[name].instance, positions[name])
    return context


def closed_form_error(t, e0, omega):
    """e(t) = e0 (1 + omega t) exp(-omega t): e'' + 2 omega e' + omega^2 e = 0 from rest (7.14, zeta = 1)."""
    t = np.asarray(t, dtype=float)
    return np.outer((1.0 + omega * t) * np.exp(-omega * t), e0)


def grasp_violation(arms, states):
    """The largest pose difference [rad, m] between the bar as held by each arm (the grasp's closure)."""
    contexts = [a.control_model.CreateDefaultContext() for a in arms]
    worst = np.zeros(6)
    for k in range(len(next(iter(states.values())))):
        poses = []
        for arm, context in zip(arms, contexts):
            arm.control_model.SetPositions(context, states[arm.name][k, :7])
            X = arm.control_model.GetFrameByName(arm.frame).CalcPoseInWorld(context) @ arm.X_EO
            poses.append(pose_vector(X))
        worst = np.maximum(worst, np.abs(pose_error(poses[1], poses[0])))
    return worst


def model_error_terms(arms, true_arms, states, mass_scale):
    """r = Lambda_+^-1 [(mu_+^ - mu_+) + (p_+^ - p_+)] and each arm's internal wrench
    (mu_i^ - mu_i) + (p_i^ - p_i) - Lambda_i r at the logged states (module docstring).

    Args:
        arms: The controller's :class:`~drake_manip.control.cooperative.CooperatingArm` list
            (models ``mass_scale`` times the arms).
        true_arms: The same arms with the true models.
        states: ``{arm name: [q, v] rows}``, one row per sample.
        mass_scale: s, the models' masses over the true ones (the bar's model is
            :func:`bar_model` of it).

    Returns:
        (r, internal): arrays of shape (samples, 6) and (arms, samples, 6).
    """
    model, true = ([a.control_model.CreateDefaultContext() for a in group] for group in (arms, true_arms))
    bar = bar_model(mass_scale)
    rs, internal = [], []
    for k in range(len(next(iter(states.values())))):
        for group, contexts in ((arms, model), (true_arms, true)):
            for arm, context in zip(group, contexts):
                arm.control_model.SetPositionsAndVelocities(context, states[arm.name][k])
        hat = augmented_object_terms(arms, model, bar)
        exact = augmented_object_terms(true_arms, true, BAR)
        r = np.linalg.solve(exact.Lambda, (hat.mu - exact.mu) + (hat.p - exact.p))
        rs.append(r)
        internal.append([(h.mu - t.mu) + (h.p - t.p) - t.Lambda @ r
                         for h, t in zip(hat.arm_terms, exact.arm_terms)])
    return np.asarray(rs), np.transpose(np.asarray(internal), (1, 0, 2))


def _rotation_vector_rate(phi, w):
    """phi' of the rotation vector phi of R R_d^T (R_d fixed) under the angular velocity w:
    J_l(phi)^-1 w = w - phi x w / 2 + c phi x (phi x w), c = 1 / theta^2 - (1 + cos theta) /
    (2 theta sin theta), theta = |phi| (SO(3)'s left Jacobian)."""
    theta = float(np.linalg.norm(phi))
    c = (1.0 / 12.0 + theta**2 / 720.0 if theta < 1e-4
         else 1.0 / theta**2 - (1.0 + np.cos(theta)) / (2.0 * theta * np.sin(theta)))
    cross = np.cross(phi, w)
    return w - 0.5 * cross + c * np.cross(phi, cross)


def model_error_motion(t, forcing, e0, omega, mass_scale):
    """e(t) of e'' + s k'_v e' + s k'_p e = u(t) from e0 at rest (7.84, 7.85).

    k'_p = omega^2, k'_v = 2 omega (zeta = 1); u, here (s - 1) x''_d + r, is taken linear
    between its samples.  Along the positions each interval is solved exactly ([e, e', u, u']
    follows the matrix exponential of its linear system); along the orientation e_o is the
    rotation vector of R R_d^T and e' the angular velocity w, so e_o' = J_l(e_o)^-1 w and
    w' = u - s k'_v w - s k'_p e_o, integrated by fourth-order Runge-Kutta at the sample steps.

    Args:
        t: The sample times [s], increasing.
        forcing: u at ``t`` (samples x 6) [rad/s^2, m/s^2].
        e0: The initial pose error (6) [rad, m].
        omega: The bar's closed-loop frequency [rad/s].
        mass_scale: s.

    Returns:
        e at ``t`` (samples x 6).
    """
    kp, kv, s = omega * omega, 2.0 * omega, mass_scale
    t, u = np.asarray(t, dtype=float), np.asarray(forcing, dtype=float)
    e0 = np.asarray(e0, dtype=float)
    a = np.array([[0.0, 1.0, 0.0, 0.0], [-s * kp, -s * kv, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                  [0.0, 0.0, 0.0, 0.0]])
    steps = np.diff(t)
    phis = {h: expm(a * h) for h in np.unique(np.round(steps, 12))}
    e = np.zeros_like(u)
    y = np.array([e0[3:], np.zeros(3)])  # rows e_p, e_p'
    z = np.concatenate([e0[:3], np.zeros(3)])  # e_o, w
    e[0] = e0

    def rate(z, torque):
        return np.concatenate([_rotation_vector_rate(z[:3], z[3:]),
                               torque - s * kv * z[3:] - s * kp * z[:3]])

    for k, h in enumerate(steps):
        slope = (u[k + 1] - u[k]) / h
        y = (phis[round(float(h), 12)] @ np.vstack([y, u[k, 3:], slope[3:]]))[:2]
        mid = u[k, :3] + 0.5 * h * slope[:3]
        k1 = rate(z, u[k, :3])
        k2 = rate(z + 0.5 * h * k1, mid)
        k3 = rate(z + 0.5 * h * k2, mid)
        k4 = rate(z + h * k3, u[k + 1, :3])
        z = z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        e[k + 1] = np.concatenate([z[:3], y[0]])
    return e


def _mass_scale(mass_scale) -> float:
    """Fig 7.20's ``mass_scale`` (default 1: exact models), checked."""
    return 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale, owner="fig7_20")


def run(duration=None, omega=None, mass_scale=None) -> FigureRun:
    """Simulates Fig 7.20: regulation from an initial pose error, then a move with a replay.

    Args:
        duration: Simulated time of each run [s] (default 1.5).
        omega: The bar's closed-loop frequency [rad/s] (default 10).
        mass_scale: s, the controller's models of the arms and the bar over the true ones
            (default 1).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale.

    Example::

        run(mass_scale=1.2).notes["mass_scale"]   # 1.2
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega = omega_option(omega, OMEGA)
    s = _mass_scale(mass_scale)
    arms, positions = setup(s)
    true_arms = arms if s == 1.0 else setup()[0]
    e0 = INITIAL_ERROR
    X_WO_d = RigidTransform(RotationMatrix.MakeZRotation(-e0[2]), X_WO_START.translation() - e0[3:])
    loop, _ = build(pose_vector(X_WO_d), omega=omega, arms=arms, mass_scale=s)
    regulation = loop.simulate(duration, context=start_context(loop, positions), max_step=TIME_STEP)
    t = regulation["object_error"].time
    e = regulation["object_error"].values[:, :6]
    states = {n: regulation[f"state_{n}"].values for n in ARM_NAMES}
    if s == 1.0:
        predicted, law = closed_form_error(t, e0, omega), "e0 (1 + omega t) exp(-omega t)"
    else:
        r, internal = model_error_terms(arms, true_arms, states, s)
        predicted, law = model_error_motion(t, r, e0, omega, s), "e_pred"
    scale = float(np.max(np.abs(e0)))
    comparisons = []
    for j, axis in enumerate(("rx", "ry", "rz", "x", "y", "z")):
        comparisons.append(Comparison(
            f"regulation: largest |e_{axis} - {law}| / max|e0|", 0.0,
            float(np.max(np.abs(e[:, j] - predicted[:, j]))) / scale, 0.01, "=", "7.84, 7.85"))
    # The slowest root of l^2 + 2 s omega l + s omega^2: the run ends at rest after 10 of its times.
    slowest = omega * (s - np.sqrt(s * s - s)) if s >= 1.0 else s * omega
    if s != 1.0 and slowest * t[-1] >= 10.0:  # at rest r = (s - 1) Lambda_+^-1 p_+, balanced by s k'_p e
        sag = float(np.linalg.norm(r[-1, 3:])) / (s * omega * omega)
        comparisons.append(Comparison(
            "regulation: rest |e_p| [m], against (s - 1) |Lambda_+^-1 p_+|_p / (s k'_p)", sag,
            float(np.linalg.norm(e[-1, 3:])), 0.01 * sag, "=", "7.83, 7.85"))
    violation = grasp_violation(arms, states)
    comparisons.append(Comparison("grasp closure: largest rotation difference [rad]", 0.0,
                                  float(np.max(violation[:3])), 1e-5, "=", "rigid grasp"))
    comparisons.append(Comparison("grasp closure: largest position difference [m]", 0.0,
                                  float(np.max(violation[3:])), 1e-5, "=", "rigid grasp"))
    # The reaction sampled at t_k is the step's from t_(k-1), which applied the shares computed
    # then; the first samples precede the constraint's first steps.
    grasp = regulation["grasp_left"].values[3:]
    share = regulation["shares"].values[2:-1, :6]
    if s != 1.0:  # the left arm's own model error is carried by the grasp
        share = share + internal[0][2:-1]
    weight = BAR.mass * 9.81
    minus = "its share" if s == 1.0 else "(its share + (mu^ - mu) + (p^ - p) - Lambda r)"
    comparisons.append(Comparison(
        f"left grasp force - {minus}, largest |difference| / (m g) (internal force)", 0.0,
        float(np.max(np.abs(grasp[:, 3:] - share[:, 3:]))) / weight, 0.01, "=", "grasp matrix"))
    comparisons.append(Comparison(
        f"left grasp moment - {minus}, largest |difference| / (m g l/2) (internal moment)", 0.0,
        float(np.max(np.abs(grasp[:, :3] - share[:, :3]))) / (weight * 0.5 * BAR_SIZE[1]), 0.01,
        "=", "grasp matrix"))

    p0 = X_WO_START.translation()
    path = straight_line(0.0, T_MOVE, p0, p0 + LIFT)
    loop2, replay = build(path, omega=omega, arms=arms, with_replay=True, mass_scale=s)
    with replay.recording():
        move = loop2.simulate(max(duration, T_MOVE + 0.2), context=start_context(loop2, positions),
                              max_step=TIME_STEP)
    e_move = move["object_error"].values[:, :6]
    t_move = move["object_error"].time
    accelerations = np.zeros((len(t_move), 6))
    accelerations[:, 3:] = path.derivative(2).vector_values(np.minimum(t_move, T_MOVE)).T
    if s == 1.0:
        e_move_pred = np.zeros_like(e_move)
        forcing = accelerations
    else:
        r_move, _ = model_error_terms(arms, true_arms,
                                      {n: move[f"state_{n}"].values for n in ARM_NAMES}, s)
        forcing = (s - 1.0) * accelerations + r_move
        e_move_pred = model_error_motion(t_move, forcing, np.zeros(6), omega, s)
    # Zero in continuous time for exact models; a first-order step leaves about dt |u| / omega,
    # u = x''_d (or the forcing (s - 1) x''_d + r of the model error).
    stepping = TIME_STEP * float(np.max(np.abs(forcing[:, 3:]))) / omega
    what = ("move: largest {} error" if s == 1.0 else "move: largest |{} error - e_pred|")
    comparisons.append(Comparison(what.format("position") + " [m]", 0.0,
                                  float(np.max(np.abs(e_move[:, 3:] - e_move_pred[:, 3:]))),
                                  2.0 * stepping, "=", "7.84, 7.85"))
    comparisons.append(Comparison(what.format("orientation") + " [rad]", 0.0,
                                  float(np.max(np.abs(e_move[:, :3] - e_move_pred[:, :3]))),
                                  2.0 * stepping / GRASP_Y, "=", "7.84, 7.85"))

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        for j, axis in enumerate(("rz", "x", "y", "z")):
            k = ("rx", "ry", "rz", "x", "y", "z").index(axis)
            unit = "rad" if axis.startswith("r") else "m"
            plot_simulated(ax, t, e[:, k], f"e_{axis} [{unit}]")
            plot_prediction(ax, t, predicted[:, k], law if j == 0 else None)
        finish_axes(ax, "object pose error e", fontsize=7,
                    title="regulation: each axis a unit mass" if s == 1.0 else
                    f"regulation, models {s:g} x the true: e'' + s k'_v e' + s k'_p e = r")
        ax = fig.add_subplot(1, 2, 2)
        tm = move["X_WO"].time
        for k, axis in ((4, "x"), (5, "y"), (6, "z")):
            plot_simulated(ax, tm, move["X_WO"].values[:, k], f"bar {axis}")
            plot_prediction(ax, move["desired"].time, move["desired"].values[:, k],
                            f"{axis}_d(t)")
            if s != 1.0:  # x_d + e_pred: where the model error holds the bar
                desired = np.interp(t_move, move["desired"].time, move["desired"].values[:, k])
                plot_prediction(ax, t_move, desired + e_move_pred[:, k - 1],
                                "x_d + e_pred" if axis == "x" else None, color="gray")
        ax.plot([], [], " ", label=f"largest |e|: {np.max(np.abs(e_move[:, 3:])) * 1e3:.3f} mm")
        finish_axes(ax, "bar position [m]", title="move: straight line, orientation held")

    notes = dict(omega=omega, zeta=1.0, time_step=TIME_STEP, bar_mass=BAR.mass,
                 bar_size=list(BAR_SIZE), initial_error=e0.tolist(), lift=LIFT.tolist(),
                 t_move=T_MOVE, stepping_bound=stepping, grasp="object welded to the left flange, weld constraint to the right",
                 distribution="min_norm", grasp_violation=violation.tolist(), mass_scale=s)
    return FigureRun(diagram=loop.diagram, results={"regulation": regulation, "move": move},
                     comparisons=comparisons, plot=plot, notes=notes,
                     attachments={REPLAY_FILE: replay.html})


def diagram(omega=None, mass_scale=None):
    """The Diagram of Fig 7.20 (holding the bar still), built without simulating it.

    ``omega``, ``mass_scale`` as in :func:`run`.
    """
    return build(pose_vector(X_WO_START), omega=omega_option(omega, OMEGA),
                 mass_scale=_mass_scale(mass_scale))[0].diagram


FIGURE = register(Figure(
    name="fig7_20", number="7.20", title="Two arms moving one object in its operational space",
    section="7.7", equations=("7.76", "7.79", "7.81", "7.82", "7.83", "7.84", "7.85"),
    run=run, options=("omega", "mass_scale"), default_duration=1.5, min_duration=1.5, diagram=diagram,
    ranges=(("mass_scale", 0.8, 1.25),),
    blocks=("x_d (object pose)", "object servo F' (7.85), F_+ = Lambda_+ F' + mu_+ + p_+, shares",
            "two arms and the bar (weld + weld constraint)", "left grasp force (weld reaction)")))
