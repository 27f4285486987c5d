# Fig 7.13 and 7.14: a constant disturbance at the plant input, rejected by PD (7.38-7.42) and PID (7.43-7.45).
"""Disturbance rejection (section 7.4, Fig 7.13 and 7.14; integral control, 7.4.2).

A constant force f_dist enters at the input of the mass, m x'' + b x' = f + f_dist
(7.38), as a step (a :class:`~drake_manip.robots.disturbance.Step` source into the
plant's applied force, kept apart from the actuation).

Fig 7.13 (``fig7_13``): the goal servo with the model-based portion.  The
error obeys e'' + k'_v e' + k'_p e = f_dist / m (7.39) and comes to rest at
e = f_dist / (m k'_p) = f_dist / k_p (7.40, 7.41); doubling omega (k'_p four
times larger) divides it by four.  With a mass estimate m^ = s m (``mass_scale``)
the loop is e'' + s k'_v e' + s k'_p e = f_dist / m and the rest error
f_dist / (m^ k'_p), still f_dist / k_p with the physical k_p = m^ k'_p.  With the
servo sampled every T (``period``) the command is held between samples; the
motion is then the exact parabolas of :func:`~drake_manip.figures._options.held_command_motion`
and the rest error is the same, the equilibrium of the held law being that of (7.40).

Fig 7.14's PID integral gain k'_i can be given (``ki``): the PID run follows (7.44, 7.45) with
that k'_i; the saturated start keeps the design's k'_i = omega^3, for which the anti-windup
comparison is made.

Fig 7.14 (``fig7_14``): the 1-DOF prismatic arm at rest at its goal when the
disturbance steps in.  Under PD (7.42) it comes to rest at x = x_d + f_dist / k_p;
under PID (7.43) the error obeys e''' + k'_v e'' + k'_p e' + k'_i e = 0 (7.45)
and returns to zero.  The PID gains put the closed-loop roots at the PD
design's -zeta omega +- i omega sqrt(1 - zeta^2) and at -omega:
k'_p = (2 zeta + 1) omega^2, k'_v = (2 zeta + 1) omega, k'_i = omega^3.

Fig 7.14's second panel, anti-windup: the same PID from a saturated start (the
arm at x = 0, the goal x_d, the disturbance from t = 0 and an actuator limited
to f_max = ``SATURATION_LIMIT``, far below the k_p x_d the servo first asks
for).  Clamping bounds the integral by z_max = f_max / (m k'_i), the largest
integral whose term the actuator can still give; conditional integration
stops the integral while the commanded force is beyond f_max and the error
would push it further.  Both rest at e = 0 (7.45); conditional integration
winds up less on the way and comes back within 1 % of x_d sooner.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from .._checks import check_period, check_positive
from ..robots.disturbance import Step
from ..robots.friction import FrictionModel
from ..design import (analyze_second_order, disturbance_steady_state_error, pid_characteristic_roots,
                      unit_mass_gains)
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, design_options, duration_or_default, held_command_motion, integrate_rk4

__all__ = ["FIGURE_7_13", "FIGURE_7_14", "build_pd", "build_pid", "build_saturated_pid", "build_servo",
           "diagram_fig7_13", "diagram_fig7_14", "pid_gains", "recovery_time", "run_fig7_13",
           "run_fig7_14"]

MASS = 2.0  # kg
DAMPING = 0.5  # N s/m (compensated by the model-based portion in Fig 7.13)
F_DIST = 4.0  # N
GOAL = 0.5  # m
SATURATION_LIMIT = 20.0  # N: the actuator's limit in the saturated start of Fig 7.14
RECOVERY_BAND = 0.01  # |e| <= 1 % of x_d counts as recovered


def pid_gains(omega: float, zeta: float):
    """(k'_p, k'_v, k'_i) with roots -zeta omega +- i omega sqrt(1 - zeta^2) and -omega of (7.45)."""
    return (2 * zeta + 1) * omega**2, (2 * zeta + 1) * omega, omega**3


def build_servo(omega: float, zeta: float, step_time: float, *, f_dist: float = F_DIST,
                mass_scale: float = 1.0, period: float | None = None):
    """Fig 7.13: goal servo, model-based portion, mass with friction and a disturbance step.

    Args:
        omega, zeta: The servo's design (7.27, 7.28).
        step_time: When the disturbance steps in [s].
        f_dist: The disturbance [N].
        mass_scale: s of the mass estimate m^ = s m.
        period: The servo's sampling period T [s] (None: continuous).
    """
    return build_one_dof_loop(
        name=f"Fig 7.13 disturbance rejection (omega = {omega:g})", controller="servo",
        plant_params=dict(mass=MASS, damping=DAMPING), omega=omega, zeta=zeta,
        mass_estimate=mass_scale * MASS, sampling_period=period,
        friction_estimate=FrictionModel(viscous=DAMPING), desired=GOAL,
        disturbance=(Step(step_time, f_dist),))


def build_pd(omega: float, zeta: float, step_time: float, *, f_dist: float = F_DIST):
    """Fig 7.14 under PD: f = -k_p (x - x_d) - k_v x' with k_p = m omega^2, k_v = 2 m zeta omega."""
    return build_one_dof_loop(
        name="Fig 7.14 prismatic arm, PD", controller="pd", plant_params=dict(mass=MASS),
        omega=omega, zeta=zeta, desired=GOAL, disturbance=(Step(step_time, f_dist),))


def build_pid(omega: float, zeta: float, step_time: float, *, f_dist: float = F_DIST, ki=None):
    """Fig 7.14 under PID: the servo (7.43) with :func:`pid_gains` and the model-based portion.

    Args:
        omega, zeta: The design of :func:`pid_gains`.
        step_time: When the disturbance steps in [s].
        f_dist: The disturbance [N].
        ki: k'_i instead of the design's omega^3.
    """
    kp1, kv1, ki1 = _pid_gains(omega, zeta, ki)
    return build_one_dof_loop(
        name="Fig 7.14 prismatic arm, PID", controller="servo", plant_params=dict(mass=MASS),
        kp=kp1, kv=kv1, ki=ki1, desired=GOAL, disturbance=(Step(step_time, f_dist),))


def build_saturated_pid(omega: float, zeta: float, anti_windup: str, *, f_dist: float = F_DIST,
                        effort_limit: float = SATURATION_LIMIT, ki=None):
    """Fig 7.14's saturated start: the PID of :func:`build_pid` with an actuator limited to f_max.

    The disturbance acts from t = 0.  ``anti_windup="clamp"`` bounds the
    integral by z_max = f_max / (m k'_i); ``"conditional"`` integrates only
    while the commanded force is within f_max or the error pulls it back.

    Args:
        omega, zeta: The design of :func:`pid_gains`.
        anti_windup: ``"clamp"`` or ``"conditional"``.
        f_dist: The disturbance [N].
        effort_limit: f_max [N].
        ki: k'_i instead of the design's omega^3.
    """
    kp1, kv1, ki1 = _pid_gains(omega, zeta, ki)
    limit = effort_limit / (MASS * ki1) if anti_windup == "clamp" else None
    return build_one_dof_loop(
        name=f"Fig 7.14 saturated start, PID, anti-windup {anti_windup}", controller="servo",
        plant_params=dict(mass=MASS, effort_limit=effort_limit), kp=kp1, kv=kv1, ki=ki1,
        integral_limit=limit, anti_windup=anti_windup, desired=GOAL,
        disturbance=(Step(0.0, f_dist),))


def recovery_time(t, e, band: float) -> float:
    """The first time after which |e| stays within ``band`` (t[0] if it always does, inf if never).

    Args:
        t: Sample times [s].
        e: The error at those times.
        band: The band's half width.
    """
    outside = np.nonzero(np.abs(np.asarray(e)) > band)[0]
    if outside.size == 0:
        return float(t[0])
    if outside[-1] == len(t) - 1:
        return float("inf")
    return float(t[outside[-1] + 1])


_design = design_options(8.0, 1.0)  # omega [rad/s], zeta


def _pid_gains(omega: float, zeta: float, ki=None):
    """:func:`pid_gains`, with k'_i replaced by the ``ki`` option when given."""
    kp1, kv1, ki1 = pid_gains(omega, zeta)
    return kp1, kv1, ki1 if ki is None else check_positive("ki", ki)


def _servo_options(period, mass_scale):
    """Fig 7.13's ``period`` (None: continuous) and ``mass_scale`` (default 1), checked."""
    period = None if period is None else check_period("period", period, owner="fig7_13")
    return period, 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale)


def _step_time_7_13(duration: float) -> float:
    """When the disturbance steps in, Fig 7.13: min(1 s, duration / 3)."""
    return min(1.0, duration / 3)


def _step_time_7_14(duration: float) -> float:
    """When the disturbance steps in, Fig 7.14: min(0.5 s, duration / 4)."""
    return min(0.5, duration / 4)


def diagram_fig7_13(omega=None, zeta=None, period=None, mass_scale=None):
    """The Diagram of the loop designed for omega, its step at the default duration's time, not
    simulated.

    ``omega``, ``zeta``, ``period``, ``mass_scale`` as in :func:`run_fig7_13`.
    """
    omega, zeta = _design(omega, zeta)
    period, scale = _servo_options(period, mass_scale)
    return build_servo(omega, zeta, _step_time_7_13(FIGURE_7_13.default_duration),
                       mass_scale=scale, period=period).diagram


def diagram_fig7_14(omega=None, zeta=None, ki=None):
    """The Diagram of the PID loop, its step at the default duration's time, not simulated.

    ``omega``, ``zeta``, ``ki`` as in :func:`run_fig7_14`.
    """
    omega, zeta = _design(omega, zeta)
    return build_pid(omega, zeta, _step_time_7_14(FIGURE_7_14.default_duration), ki=ki).diagram


def _step_response(analysis, t, t0, rest):
    """Response of x'' + k'_v x' + k'_p x = k'_p rest from rest at 0 starting at t0 (zero before)."""
    return np.where(t >= t0, analysis.response(np.maximum(t - t0, 0.0), 0.0, 0.0, x_eq=rest), 0.0)


def run_fig7_13(duration=None, omega=None, zeta=None, period=None, mass_scale=None) -> FigureRun:
    """Goal move, then a disturbance step; omega and 2 omega; the rest error against (7.41).

    Args:
        duration: Simulated time [s] (default 4 s; the step comes at min(1 s, duration / 3)).
        omega: Designed closed-loop frequency [rad/s] of the first run (default 8).
        zeta: Designed damping ratio (default 1).
        period: The servo's sampling period T [s] (default: continuous).
        mass_scale: s of the mass estimate m^ = s m (default 1, a perfect estimate).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta, a period
            below the simulation's resolution.
    """
    duration = duration_or_default(duration, FIGURE_7_13.default_duration)
    omega, zeta = _design(omega, zeta)
    period, scale = _servo_options(period, mass_scale)
    step_time = _step_time_7_13(duration)
    results, errors, predicted, rest = {}, {}, {}, {}
    comparisons = []
    loop = None
    for key, w in (("omega", omega), ("two_omega", 2 * omega)):
        lp = build_servo(w, zeta, step_time, mass_scale=scale, period=period)
        loop = loop or lp
        kp1, kv1 = unit_mass_gains(w, zeta)
        res = lp.simulate(duration, positions=[0.0], velocities=[0.0], **PRECISE)
        s = res["state"]
        e = s["x"] - GOAL
        # (7.41) with the physical k_p = m^ k'_p.
        rest[key] = disturbance_steady_state_error(F_DIST, mass=scale * MASS, kp_prime=kp1)
        if period is None:
            # (7.39), e'' + s k'_v e' + s k'_p e = f_dist / m: the goal response plus the
            # response to f_dist / m from the step on.
            unit = analyze_second_order(1.0, scale * kv1, scale * kp1)
            predicted[key] = unit.response(s.time, -GOAL, 0.0) + _step_response(
                unit, s.time, step_time, rest[key])
            shape = "closed form of (7.39)"
        else:
            x = held_command_motion(s.time, command=lambda x, v, t: -kp1 * (x - GOAL) - kv1 * v,
                                    period=period, gain=scale, steps=((step_time, F_DIST / MASS),))
            predicted[key] = x - GOAL
            shape = f"exact motion under the command held every T = {period:g} s"
        results[key], errors[key] = res, (s.time, e)
        comparisons += [
            Comparison(f"steady-state error f_dist / k_p, omega = {w:g} rad/s [m]", rest[key],
                       float(e[-1]), 1e-6, "=", "7.41"),
            Comparison(f"max |e - {shape}|, omega = {w:g} rad/s [m]", 0.0,
                       float(np.max(np.abs(e - predicted[key]))), 1e-6, "=", "7.39"),
        ]
    comparisons.append(Comparison("ratio of the rest errors, omega / 2 omega", 4.0,
                                  float(errors["omega"][1][-1] / errors["two_omega"][1][-1]), 1e-4,
                                  "=", "7.41"))

    def plot(fig):
        ax = fig.add_subplot(1, 1, 1)
        for key, w in (("omega", omega), ("two_omega", 2 * omega)):
            t, e = errors[key]
            plot_simulated(ax, t, e, f"e = x - x_d, omega = {w:g} rad/s")
            plot_prediction(ax, t, predicted[key], ("closed form (7.39)" if period is None else
                                                    "held command, exact") if key == "omega" else None)
            ax.axhline(rest[key], color="gray", linestyle=":", linewidth=1.0)
            ax.annotate(f"f_dist / k_p = {rest[key]:.4g} m (7.41)", (t[-1], rest[key]),
                        textcoords="offset points", xytext=(-150, 4), fontsize=7)
        ax.axvline(step_time, color="gray", linewidth=0.6)
        ax.set_ylim(-0.05, 2.5 * rest["omega"])
        finish_axes(ax, "error e = x - x_d [m]", fontsize=7, loc="upper left",
                    title=(f"m = {MASS:g} kg, goal {GOAL:g} m, f_dist = {F_DIST:g} N from "
                           f"t = {step_time:g} s, zeta = {zeta:g}"))

    return FigureRun(diagram=loop.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(mass=MASS, damping=DAMPING, f_dist=F_DIST, goal=GOAL, omega=omega,
                                zeta=zeta, step_time=step_time, sampling_period=period,
                                mass_scale=scale, **PRECISE))


def run_fig7_14(duration=None, omega=None, zeta=None, ki=None) -> FigureRun:
    """The arm at its goal, a disturbance step; PD rests at x_d + f_dist / k_p, PID at x_d.

    Args:
        duration: Simulated time [s] (default 4 s; the step comes at min(0.5 s, duration / 4)).
        omega: Designed closed-loop frequency [rad/s] (default 8).
        zeta: Designed damping ratio (default 1).
        ki: The PID run's k'_i (default omega^3 of :func:`pid_gains`; the saturated start
            keeps omega^3).

    Raises:
        ValueError: A non-positive duration, omega or ki, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_7_14.default_duration)
    omega, zeta = _design(omega, zeta)
    step_time = _step_time_7_14(duration)
    pd, pid = build_pd(omega, zeta, step_time), build_pid(omega, zeta, step_time, ki=ki)
    kp = pd.info["kp"]
    kp1, kv1, ki1 = _pid_gains(omega, zeta, ki)
    res_pd = pd.simulate(duration, positions=[GOAL], velocities=[0.0], **PRECISE)
    res_pid = pid.simulate(duration, positions=[GOAL], velocities=[0.0], **PRECISE)
    s_pd, s_pid = res_pd["state"], res_pid["state"]

    x_rest_pd = GOAL + disturbance_steady_state_error(F_DIST, kp)  # Fig 7.14: x = x_d + f_dist / k_p
    closed = analyze_second_order(MASS, pd.info["kv"], kp)  # (7.42) with f_dist
    x_pd = GOAL + _step_response(closed, s_pd.time, step_time, x_rest_pd - GOAL)

    def pid_error(t, y):  # (7.44) as a first-order system in (integral of e, e, e')
        z, e, de = y
        f = F_DIST if t >= step_time else 0.0
        return np.array([e, de, f / MASS - kv1 * de - kp1 * e - ki1 * z])

    t_rk, y_rk = integrate_rk4(pid_error, [0.0, 0.0, 0.0], duration, 1e-3, breaks=(step_time,))
    e_pid = s_pid["x"] - GOAL
    e_pid_pred = np.interp(s_pid.time, t_rk, y_rk[:, 1])

    context = pid.create_context(positions=[GOAL], velocities=[0.0])
    linear = Linearize(pid.diagram, context, InputPortSelection.kNoInput, OutputPortSelection.kNoOutput)
    poles = np.sort_complex(np.linalg.eigvals(linear.A()))
    roots = pid_characteristic_roots(kp1, kv1, ki1)  # s^3 + k'_v s^2 + k'_p s + k'_i (7.45)
    # Match each pole with its nearest root (a triple root at zeta = 1 is ill-conditioned: compare
    # the characteristic polynomials' coefficients instead).
    coefficients = np.real(np.poly(poles))
    comparisons = [
        Comparison("PD: rest position x_d + f_dist / k_p [m]", x_rest_pd, float(s_pd["x"][-1]), 1e-6,
                   "=", "7.41, 7.42"),
        Comparison("PD: max |x - closed form of (7.42) with f_dist| [m]", 0.0,
                   float(np.max(np.abs(s_pd["x"] - x_pd))), 1e-6, "=", "7.42"),
        Comparison("PID: steady-state error [m]", 0.0, float(e_pid[-1]), 1e-6, "=", "7.45"),
        Comparison("PID: max |e - RK4 of (7.44)| [m]", 0.0,
                   float(np.max(np.abs(e_pid - e_pid_pred))), 1e-6, "=", "7.44"),
        Comparison("PID: max |coefficient of Linearize's char. polynomial - (1, k'_v, k'_p, k'_i)|",
                   0.0, float(np.max(np.abs(coefficients - [1.0, kv1, kp1, ki1]))), 1e-6, "=",
                   "7.45"),
    ]

    res_saturated = {k: build_saturated_pid(omega, zeta, k).simulate(
        duration, positions=[0.0], velocities=[0.0], **PRECISE) for k in ("clamp", "conditional")}
    saturated = {k: v["state"] for k, v in res_saturated.items()}
    band = RECOVERY_BAND * GOAL
    t_recover = {k: recovery_time(v.time, v["x"] - GOAL, band) for k, v in saturated.items()}
    comparisons += [
        Comparison(f"saturated start (f_max = {SATURATION_LIMIT:g} N): time to stay within "
                   f"|e| <= {band:g} m [s], conditional integration < clamping",
                   t_recover["clamp"], t_recover["conditional"], 0.0, "<", "7.43"),
        Comparison("saturated start, clamping: steady-state error [m]", 0.0,
                   float(saturated["clamp"]["x"][-1] - GOAL), 1e-6, "=", "7.45"),
        Comparison("saturated start, conditional integration: steady-state error [m]", 0.0,
                   float(saturated["conditional"]["x"][-1] - GOAL), 1e-6, "=", "7.45"),
    ]

    def plot(fig):
        fig.set_size_inches(12, 6)
        below = dict(ncol=2)  # finish_axes puts the legend under the axes
        ax = fig.add_subplot(1, 2, 1)
        plot_simulated(ax, s_pd.time, s_pd["x"], f"PD: k_p = {kp:.4g} N/m")
        plot_simulated(ax, s_pid.time, s_pid["x"],
                       f"PID: k'_p = {kp1:.4g}, k'_v = {kv1:.4g}, k'_i = {ki1:.4g}")
        plot_prediction(ax, s_pd.time, x_pd, "closed form (7.42)")
        plot_prediction(ax, t_rk, GOAL + y_rk[:, 1], "RK4 of (7.44)", color="gray")
        ax.axhline(GOAL, color="gray", linewidth=0.6)
        ax.axhline(x_rest_pd, color="gray", linestyle=":", linewidth=1.0)
        ax.annotate(f"x_d + f_dist / k_p = {x_rest_pd:.5g} m", (s_pd.time[-1], x_rest_pd),
                    textcoords="offset points", xytext=(-150, -12), fontsize=8)
        ax.axvline(step_time, color="gray", linewidth=0.6)
        finish_axes(ax, "position x [m]", **below,
                    title=(f"at rest at x_d = {GOAL:g} m, f_dist = {F_DIST:g} N from t = {step_time:g} s\n"
                           f"m = {MASS:g} kg, omega = {omega:g} rad/s, zeta = {zeta:g}"))
        ax = fig.add_subplot(1, 2, 2)
        z_max = SATURATION_LIMIT / (MASS * pid_gains(omega, zeta)[2])
        for anti_windup, label in (("clamp", f"clamping |z| <= f_max / (m k'_i) = {z_max:.3g} m s"),
                                   ("conditional", "conditional integration")):
            s_aw = saturated[anti_windup]
            plot_simulated(ax, s_aw.time, s_aw["x"],
                           f"{label}: within 1 % from t = {t_recover[anti_windup]:.3g} s")
        ax.axhspan(GOAL - band, GOAL + band, color="gray", alpha=0.3, linewidth=0,
                   label=f"|e| <= {band:g} m")
        ax.axhline(GOAL, color="gray", linewidth=0.6)
        finish_axes(ax, "position x [m]", **{**below, "ncol": 1},
                    title=(f"PID anti-windup: start at x = 0, f_dist = {F_DIST:g} N from t = 0\n"
                           f"actuator limit f_max = {SATURATION_LIMIT:g} N"))

    return FigureRun(diagram=pid.diagram, results=dict(pd=res_pd, pid=res_pid,
                                                  saturated_clamp=res_saturated["clamp"],
                                                  saturated_conditional=res_saturated["conditional"]),
                     comparisons=comparisons,
                     plot=plot,
                     notes=dict(mass=MASS, f_dist=F_DIST, goal=GOAL, omega=omega, zeta=zeta,
                                step_time=step_time, kp=kp, kp_prime=kp1, kv_prime=kv1, ki_prime=ki1,
                                saturation_limit=SATURATION_LIMIT, recovery_times=t_recover,
                                pid_roots=[str(r) for r in roots], poles=[str(p) for p in poles],
                                **PRECISE))


FIGURE_7_13 = register(Figure(
    name="fig7_13", number="7.13", title="Disturbance rejection: steady-state error f_dist / k_p",
    section="7.4", equations=("7.38", "7.39", "7.40", "7.41"),
    run=run_fig7_13, options=("omega", "zeta", "period", "mass_scale"), default_duration=4.0,
    min_duration=4.0, diagram=diagram_fig7_13,
    # The held law is stable up to 2 omega T = 1 (zeta = 1); the default 2 omega = 16 rad/s.  With
    # m^ = s m the loop's slowest pole is -5.5 rad/s at s = 1.25 and -6.4 rad/s at s = 0.8: the
    # rest errors are reached to 1e-6 m three seconds after the step.
    ranges=(("period", 1e-4, 0.05), ("mass_scale", 0.8, 1.25)),
    blocks=("goal x_d", "servo", "model-based portion", "disturbance f_dist", "plant")))

FIGURE_7_14 = register(Figure(
    name="fig7_14", number="7.14", title="1-DOF prismatic arm under a disturbance: PD, then PID",
    section="7.4.2", equations=("7.41", "7.42", "7.43", "7.44", "7.45"),
    run=run_fig7_14, options=("omega", "zeta", "ki"), default_duration=4.0, min_duration=3.0,
    diagram=diagram_fig7_14,
    # At the default design the slowest root of (7.45) is then faster than -4 rad/s: the PID runs
    # settle to 1e-6 m within min_duration (-2 rad/s at k'_i = 300, -2.3 at 2000).
    ranges=(("ki", 450.0, 1000.0),),
    blocks=("goal x_d", "servo", "model-based portion", "disturbance f_dist", "plant")))
