# The two-link computed-torque task in bdsim with roboticstoolbox-python's dynamics blocks.
"""The benchmark's two-link tracking task as a bdsim block diagram.

bdsim (block-diagram simulation in Python) with roboticstoolbox-python's robot
blocks is the best-known Python robot simulator of this kind. The diagram is the
computed-torque loop of Corke's *Robotics, Vision and Control* (the ``IDYN`` block
fed by the servo's acceleration, the ``FDYN`` block as the arm):

    TIME -> FUNCTION (q_d, q_d', q_d'') -> SUM/GAIN servo -> IDYN -> FDYN -> (q, q')

The arm is a ``DHRobot`` of two revolute links with point masses at the link ends
(standard DH: link i's frame sits at its distal end, so the centre of mass offset r
is zero and the inertia tensor is zero), moving in the DH x-y plane with gravity
along -y, which is the two-link arm of :mod:`drake_manip.robots.models` (q = 0 horizontal,
positive q raising the arm). :func:`physics_check` compares its M(q) and g(q) with
Drake's and the desired trajectory with the Drake task's; the benchmark refuses to
report a ratio when they disagree.

bdsim and roboticstoolbox-python are in the ``bench`` extra only; :func:`unavailable`
says why they cannot be used here (None when they can).
"""

from __future__ import annotations

import contextlib
import io
import time

import numpy as np

from drake_manip.robots import TwoLinkParams, default_params

from .tasks import TrackingTask, desired_from_drake, make_arm_plant

__all__ = ["BdsimLoop", "physics_check", "rtb_two_link_arm", "unavailable", "versions"]

GRAVITY = 9.81
"""Drake's default gravity magnitude, m/s^2 (MultibodyPlant's default)."""


def unavailable() -> str | None:
    """None if bdsim and roboticstoolbox-python import here, else the reason."""
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            import bdsim  # noqa: F401
            import roboticstoolbox  # noqa: F401
    except Exception as err:  # ImportError, or a broken installation
        return f"{type(err).__name__}: {err} (install the bench extra: pip install -e '.[bench]')"
    return None


def versions() -> dict[str, str]:
    """Versions of bdsim, roboticstoolbox-python, spatialmath-python and scipy."""
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in ("bdsim", "roboticstoolbox-python", "spatialmath-python", "scipy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out


def rtb_two_link_arm(params: TwoLinkParams | None = None):
    """The two-link arm as a roboticstoolbox-python ``DHRobot`` (point masses, gravity in the plane).

    Raises:
        ValueError: ``params.plane`` is not ``"vertical"`` (only that task is built here),
            or the arm has joint damping (rtb's viscous friction is a motor term).
    """
    import roboticstoolbox as rtb

    p = params or default_params("two_link_arm")
    if p.plane != "vertical":
        raise ValueError(f"params.plane must be 'vertical', got {p.plane!r}")
    if any(p.damping):
        raise ValueError(f"params.damping must be zero, got {p.damping!r}")
    links = [rtb.RevoluteDH(a=length, m=mass, r=[0.0, 0.0, 0.0], I=np.zeros(3), Jm=0.0, G=1.0,
                            B=0.0, Tc=[0.0, 0.0])
             for mass, length in ((p.m1, p.l1), (p.m2, p.l2))]
    return rtb.DHRobot(links, name="two_link_arm", gravity=[0.0, -GRAVITY, 0.0])


def physics_check(task: TrackingTask, robot, *, num_states: int = 6, seed: int = 1,
                  times=None) -> dict:
    """Compares the rtb robot and the bdsim trajectory with the Drake task.

    M(q) from ``CalcMassMatrix`` against ``robot.inertia(q)``; g(q) = -``CalcGravityGeneralizedForces``
    against ``robot.gravload(q)``; the bias C(q, q') q' + g(q) from ``CalcBiasTerm`` against
    ``robot.rne(q, q', 0)``; the desired trajectory of the Drake diagram against the one
    the bdsim diagram evaluates (:meth:`TrackingTask.desired`), at ``times``.

    Returns:
        ``{"mass_matrix": max abs difference, "gravity": ..., "bias": ..., "trajectory": ...,
        "scale": {...}, "states": number checked}``.
    """
    plant = make_arm_plant(task.arm)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(seed)
    n = plant.num_positions()
    diff = {"mass_matrix": 0.0, "gravity": 0.0, "bias": 0.0}
    scale = {"mass_matrix": 0.0, "gravity": 0.0, "bias": 0.0}
    for _ in range(num_states):
        q, v = rng.uniform(-np.pi, np.pi, n), rng.uniform(-2.0, 2.0, n)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        M = plant.CalcMassMatrix(context)
        g = -plant.CalcGravityGeneralizedForces(context)
        h = plant.CalcBiasTerm(context) + g
        for key, ours, theirs in (("mass_matrix", M, robot.inertia(q)),
                                  ("gravity", g, robot.gravload(q)),
                                  ("bias", h, robot.rne(q, v, np.zeros(n)))):
            diff[key] = max(diff[key], float(np.abs(np.asarray(theirs) - ours).max()))
            scale[key] = max(scale[key], float(np.abs(ours).max()))
    times = np.linspace(0.0, 5.0, 11) if times is None else np.asarray(times, dtype=float)
    drake_q, drake_v, drake_a = desired_from_drake(task, times)
    q_d, v_d, a_d = task.desired(times)
    diff["trajectory"] = float(max(np.abs(drake_q - q_d).max(), np.abs(drake_v - v_d).max(),
                                   np.abs(drake_a - a_d).max()))
    scale["trajectory"] = float(np.abs(a_d).max())
    return {**diff, "scale": scale, "states": num_states}


class BdsimLoop:
    """The computed-torque tracking loop of ``task`` (two-link arm) as a compiled bdsim diagram.

    Args:
        task: The two-link task (same gains, trajectory and initial state as the Drake loops).
        robot: The rtb robot (default :func:`rtb_two_link_arm`).
    """

    def __init__(self, task: TrackingTask, robot=None):
        import bdsim

        if task.num_dofs != 2:
            raise ValueError(f"task must be the two-link task, got {task.num_dofs} joints")
        self.task = task
        self.robot = robot or rtb_two_link_arm()
        self.last_stats: dict = {}
        with contextlib.redirect_stdout(io.StringIO()):
            self.sim = bdsim.BDSim(sysargs=False, graphics=False, animation=False,
                                   progress=False, quiet=True, banner=False)
            self.diagram = self._build()

    def _build(self):
        task, robot = self.task, self.robot
        bd = self.sim.blockdiagram(name="computed_torque")
        clock = bd.TIME()
        desired = bd.FUNCTION(lambda t: list(task.desired(t)), nin=1, nout=3, name="desired")
        arm = bd.FDYN(robot, q0=task.nominal, name="arm")
        position_error = bd.SUM("+-", name="q_d - q")
        velocity_error = bd.SUM("+-", name="q_d' - q'")
        kp = bd.GAIN(np.diag(task.kp), name="k_p")
        kv = bd.GAIN(np.diag(task.kv), name="k_v")
        command = bd.SUM("+++", name="tau'")
        idyn = bd.IDYN(robot, name="inverse dynamics")
        unused = bd.NULL(name="qdd")
        bd.connect(clock, desired)
        bd.connect(desired[0], position_error[0])
        bd.connect(arm[0], position_error[1])
        bd.connect(desired[1], velocity_error[0])
        bd.connect(arm[1], velocity_error[1])
        bd.connect(position_error, kp)
        bd.connect(velocity_error, kv)
        bd.connect(desired[2], command[0])
        bd.connect(kp, command[1])
        bd.connect(kv, command[2])
        bd.connect(arm[0], idyn[0])
        bd.connect(arm[1], idyn[1])
        bd.connect(command, idyn[2])
        bd.connect(idyn, arm)
        bd.connect(arm[2], unused)
        bd.compile(verbose=False)
        return bd

    def run(self, duration: float, *, solver: str = "RK45", rtol: float = 1e-3,
            atol: float = 1e-6, dt: float | None = None, max_step: float = 0.1):
        """One simulation; returns (wall s, CPU s, bdsim's result with ``t`` and ``x`` = [q, q'])."""
        with contextlib.redirect_stdout(io.StringIO()):
            wall, cpu = time.perf_counter(), time.process_time()
            out = self.sim.run(self.diagram, duration, dt=dt, max_step=max_step, solver=solver,
                               solver_args={"rtol": rtol, "atol": atol})
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        return wall, cpu, out

    def sampled_run(self, times, **options):
        """One run reporting at the uniformly spaced ``times`` (from 0).

        Returns:
            (wall s, CPU s, positions of shape (len(times), 2)).
        """
        times = np.asarray(times, dtype=float)
        dt = float(times[1] - times[0])
        wall, cpu, out = self.run(float(times[-1]), dt=dt, **options)
        stats = getattr(out, "stats", None)
        self.last_stats = {"derivative_evaluations": getattr(stats, "ydot_calls", None)}
        q = np.asarray(out.x)[:, :2]
        t = np.asarray(out.t)
        return wall, cpu, np.stack([np.interp(times, t, q[:, j]) for j in range(2)], axis=-1)
