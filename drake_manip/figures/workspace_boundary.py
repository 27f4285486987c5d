# Operational space control at the boundary of the workspace: the 7-DOF arm driven past its reach, with and without the singular-direction handling.
"""Operational space control at the workspace boundary (sections 7.7.2-7.7.3, 7.79, 7.83).

The 7-DOF arm's end effector is driven along a straight line, over 2 s, to a
point 5 cm beyond full stretch (along the ray from the shoulder, the axis of
joint 2, through the start), then held there.  Its position task's
J M^-1 J^T loses rank as the arm stretches: Lambda = (J M^-1 J^T)^-1 (7.79)
grows without bound along the radial direction, and the exact law (7.83)
with only the Lambda regularization (r_0 = 0.01) saturates the torques and
whips the joints.  With the singular-direction handling
(:mod:`drake_manip.control.singularity`: the radial task force blended out as
r = sigma_min / sigma_max closes, the joint motion along it damped, a
joint-speed guard) and the joint-limit guard
(:mod:`drake_manip.control.joint_limits`) the arm stops at the boundary.
Measured against the targets:

- after the line crosses the boundary, peak joint speed <= 3 rad/s;
- every joint inside its limits; final joint speed < 0.05 rad/s;
- the end effector within 1 cm of the closest reachable point toward the
  target: the shoulder plus the full-stretch reach (the distance from the
  shoulder to the end effector at q = 0, where the iiwa is straight) along
  the ray.

The handled run is written as a Meshcat replay (``replay.html``).
"""

from __future__ import annotations

import math

import numpy as np

from ..control.operational_space import OperationalSpaceController, operational_space_terms
from ..control.singularity import SingularityHandling
from ..control.task_space import OperationalTask
from ..loops.simulation import LoopBuilder
from ..loops.task_trajectories import TaskTrajectorySource, straight_line
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..output.replay import REPLAY_FILE, Replay
from ..robots import add_model_to_builder, frame_pose, make_plant
from . import Comparison, Figure, FigureRun, register
from ._options import duration_or_default, omega_option, zeta_option

__all__ = ["FIGURE", "IIWA_Q0", "boundary_measures", "build", "diagram", "iiwa_reach", "run"]

IIWA_Q0 = np.array([0.1, 0.6, -0.1, -1.3, 0.2, 0.9, 0.3])
SHOULDER_JOINT = "iiwa_joint_2"
T_MOVE = 2.0
BEYOND = 0.05  # [m] past full stretch
TASK = OperationalTask.position()
CONTROLLER = "operational space controller (7.83, 7.85)"
SOURCE = "x_d(t): straight line past the reach, then held"
MAX_SPEED, FINAL_SPEED, REACH_TOLERANCE = 3.0, 0.05, 0.01


def iiwa_reach(model):
    """(shoulder point, full-stretch reach) of the iiwa: joint 2's origin and its distance to the end effector at q = 0."""
    context = model.CreateDefaultContext()
    shoulder = model.GetJointByName(SHOULDER_JOINT).frame_on_child().CalcPoseInWorld(context)
    p_shoulder = shoulder.translation()
    return p_shoulder, float(np.linalg.norm(frame_pose(model, np.zeros(7)).translation() - p_shoulder))


def build(*, handled=True, omega=20.0, zeta=1.0, with_replay=False, beyond=BEYOND):
    """The iiwa driven ``beyond`` [m] past full stretch: (ControlLoop, Replay or None).

    Args:
        handled: The OSC with its singular-direction handling and joint-limit
            guard (True) or with the Lambda regularization alone (False).
        omega: Task-space frequency [rad/s].
        zeta: Task-space damping ratio.
        with_replay: Record a Meshcat replay.
        beyond: Distance of the target past full stretch [m] (0: at the boundary).
    """
    label = "with" if handled else "without"
    loop = LoopBuilder(f"OSC at the workspace boundary, {label} the singularity handling")
    if with_replay:
        plant, scene_graph, _ = add_model_to_builder(loop.builder, "iiwa14")
    else:
        plant, _ = make_plant("iiwa14")
        loop.add("plant", plant)
    model, _ = make_plant("iiwa14")
    p0 = frame_pose(model, IIWA_Q0).translation()
    p_shoulder, reach = iiwa_reach(model)
    u = (p0 - p_shoulder) / np.linalg.norm(p0 - p_shoulder)
    target = p_shoulder + (reach + beyond) * u
    path = straight_line(0.0, T_MOVE, p0, target)
    source = loop.add(SOURCE, TaskTrajectorySource(path))
    extra = {} if handled else dict(singularity_handling=None, joint_limits=None)
    osc = loop.add(CONTROLLER, OperationalSpaceController(model, TASK, omega=omega, zeta=zeta,
                                                          posture=IIWA_Q0, **extra))
    loop.connect(plant.get_state_output_port(), osc.get_input_port_estimated_state())
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        loop.connect(source.GetOutputPort(name), osc.GetInputPort(name))
    loop.connect(osc.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), publish_period=0.005)
    replay = Replay(loop.builder, scene_graph) if with_replay else None
    # The line crosses the sphere of full stretch at s with |p0 + s (target - p0) - shoulder| = reach.
    s_cross = (reach - np.linalg.norm(p0 - p_shoulder)) / (reach + beyond - np.linalg.norm(p0 - p_shoulder))
    info = dict(target=target, closest=p_shoulder + reach * u, direction=u,
                t_boundary=T_MOVE * float(s_cross))
    return loop.build(plant, **info), replay


def boundary_measures(model, result, t_boundary):
    """Peak speed after ``t_boundary``, final speed, end-effector track and r = sigma_min / sigma_max.

    Args:
        model: The iiwa control model.
        result: The run's SimulationResult (``state`` logged).
        t_boundary: When the desired line crosses full stretch [s].
    """
    t, x = result["state"].time, result["state"].values
    q, v = x[:, :7], x[:, 7:]
    context = model.CreateDefaultContext()
    ee, ratio = [], []
    for qi in q:
        model.SetPositions(context, qi)
        ee.append(frame_pose(model, qi).translation())
        terms = operational_space_terms(model, context, TASK)
        lam = np.linalg.eigvalsh(terms.Lambda_inv * np.outer(terms.scaling, terms.scaling))
        ratio.append(np.sqrt(max(lam[0], 0.0) / lam[-1]))
    speed = np.max(np.abs(v), axis=1)
    return dict(t=t, q=q, speed=speed, ee=np.array(ee), ratio=np.array(ratio),
                peak_after=float(np.max(after)) if (after := speed[t >= t_boundary]).size else math.nan,
                final_speed=float(speed[-1]))  # peak_after is NaN for a run that ends before the crossing


def diagram(omega=None, zeta=None):
    """The Diagram of the handled run, not simulated (``omega``, ``zeta`` as in :func:`run`).

    Args:
        omega: Task-space frequency [rad/s] (default 20).
        zeta: Task-space damping ratio (default 1).
    """
    return build(omega=omega_option(omega, 20.0), zeta=zeta_option(zeta, 1.0))[0].diagram


def run(duration=None, omega=None, zeta=None) -> FigureRun:
    """Drives the iiwa past its reach with and without the handling and checks the targets.

    Args:
        duration: Simulated time [s] (default 4: the 2 s line, then 2 s held).
        omega: Task-space frequency [rad/s] (default 20).
        zeta: Task-space damping ratio (default 1).
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = omega_option(omega, 20.0), zeta_option(zeta, 1.0)
    model, _ = make_plant("iiwa14")
    lower, upper = model.GetPositionLowerLimits(), model.GetPositionUpperLimits()
    results, measures = {}, {}
    for handled in (True, False):
        loop, replay = build(handled=handled, omega=omega, zeta=zeta, with_replay=handled)
        simulate = lambda: loop.simulate(  # noqa: E731
            duration, positions=IIWA_Q0, velocities=np.zeros(7),
            accuracy=1e-6 if handled else 1e-4, max_step=2e-3)
        if replay is not None:
            with replay.recording():
                results["handled"] = simulate()
            html = replay.html
            info = loop.info
        else:
            results["regularized_only"] = simulate()
    for key, result in results.items():
        measures[key] = boundary_measures(model, result, info["t_boundary"])
    h, b = measures["handled"], measures["regularized_only"]
    inside = float(np.min(np.minimum(h["q"] - lower, upper - h["q"])))
    distance = float(np.linalg.norm(h["ee"][-1] - info["closest"]))
    comparisons = [
        Comparison("handled: peak joint speed after the line crosses full stretch [rad/s]",
                   MAX_SPEED, h["peak_after"], 0.0, "<", "7.83 (handled)"),
        Comparison("handled: final joint speed [rad/s]", FINAL_SPEED, h["final_speed"], 0.0, "<",
                   "7.83 (handled)"),
        Comparison("handled: smallest distance of a joint to its limit [rad]", 0.0, inside, 0.0, ">",
                   "joint limits"),
        Comparison("handled: |end effector - closest reachable point toward the target| [m]", 0.0,
                   distance, REACH_TOLERANCE, "=", "reach"),
        Comparison("regularized only: peak joint speed after crossing / the handled run's", 2.0,
                   b["peak_after"] / h["peak_after"], 0.0, ">", "7.79 (r_0 = 0.01)"),
    ]

    def plot(fig):
        ax = fig.add_subplot(2, 2, 1)
        plot_simulated(ax, h["t"], h["speed"], "handled")
        plot_simulated(ax, b["t"], b["speed"], "Lambda regularized only (r_0 = 0.01)", alpha=0.7)
        ax.axhline(MAX_SPEED, color="gray", linestyle="--", linewidth=0.8, label="target 3 rad/s")
        ax.axvline(info["t_boundary"], color="gray", linewidth=0.6,
                   label="x_d crosses full stretch")
        ax.set_yscale("log")
        finish_axes(ax, "max_j |q'_j| [rad/s]", title="peak joint speed")
        ax = fig.add_subplot(2, 2, 2)
        for m, name in ((h, "handled"), (b, "Lambda regularized only")):
            plot_simulated(ax, m["t"], np.linalg.norm(m["ee"] - info["target"], axis=1), name)
        plot_prediction(ax, [h["t"][0], h["t"][-1]], [BEYOND, BEYOND],
                        "closest reachable: 5 cm from the target")
        finish_axes(ax, "|p - target| [m]", title="distance to the target")
        ax = fig.add_subplot(2, 2, 3)
        plot_simulated(ax, h["t"], h["ratio"], "handled")
        plot_simulated(ax, b["t"], b["ratio"], "Lambda regularized only", alpha=0.7)
        ax.axhline(0.01, color="gray", linestyle=":", linewidth=0.8, label="r_0 = 0.01")
        r_low, r_high = SingularityHandling().thresholds(mixed=False)
        ax.axhspan(r_low, r_high, color="C0", alpha=0.12,
                   label=f"blend band {r_low:g} < r < {r_high:g}")
        ax.set_yscale("log")
        finish_axes(ax, "r = sigma_min / sigma_max", xlabel="t [s]",
                    title="singularity measure")
        ax = fig.add_subplot(2, 2, 4)
        for j in range(7):
            ax.plot(h["t"], h["q"][:, j], linewidth=1.2, label=f"q{j + 1}")
        finish_axes(ax, "q (handled) [rad]", xlabel="t [s]", ncol=4,
                    title="joints, handled run")

    notes = dict(omega=omega, zeta=zeta, q0=IIWA_Q0.tolist(), target=info["target"].tolist(),
                 closest=info["closest"].tolist(), t_boundary=info["t_boundary"],
                 peak_speed_after_handled=h["peak_after"], peak_speed_after_regularized=b["peak_after"])
    # The picture is the handled loop without the replay's SceneGraph and Meshcat, as diagram() builds it.
    return FigureRun(diagram=diagram(omega, zeta), results=results, comparisons=comparisons, plot=plot,
                     notes=notes, attachments={REPLAY_FILE: html})


FIGURE = register(Figure(
    name="workspace_boundary", number="7.21b", title="Operational space control at the workspace boundary",
    section="7.7", equations=("7.79", "7.83", "7.85"), run=run, options=("omega", "zeta"),
    default_duration=4.0, min_duration=4.0, diagram=diagram,
    blocks=(SOURCE, CONTROLLER, "plant")))
