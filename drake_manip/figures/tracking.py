# Fig 7.12: trajectory tracking with acceleration feed-forward, f' = x''_d - k'_v e' - k'_p e (7.35-7.37).
"""Motion control (section 7.3.2, Fig 7.12).

The mass with viscous friction m x'' + b x' = f follows a quintic x_d(t) from
0 to 1 m in 2 s under the model-based portion f = m^ f' + b^ x' and the
tracking servo f' = x''_d - k'_v (x' - x'_d) - k'_p (x - x_d) (7.35).  With a
perfect model the error obeys e'' + k'_v e' + k'_p e = 0 (7.36, 7.37): it stays
zero from zero initial error and decays as that equation's closed form from a
non-zero one.

Two more runs show what the chapter's equations predict when the assumptions
fail, each against an independent fourth-order Runge-Kutta solution (numpy)
of the predicted error equation, with the quintic's x''_d written out:

- without the feed-forward x''_d: e'' + k'_v e' + k'_p e = -x''_d;
- with a mass error m^ = s m (s = 1.2, the ``mass_scale`` option; 7.65 for one axis,
  x'' = (m^/m) f' + (b^ - b) x'/m with b^ = b):
  e'' = (m^/m - 1) x''_d - (m^/m) (k'_v e' + k'_p e).

With the servo sampled every T (the ``period`` option) each run's command f'_k, computed from
x, x' and x_d, x'_d, x''_d at t_k = k T, is held until the next sample; the friction estimate
still cancels b x', so x'' = (m^/m) f'_k and each run is predicted by its exact motion
(:func:`~drake_manip.figures._options.held_command_motion`) instead of (7.37) and (7.65).
"""

from __future__ import annotations

import numpy as np

from .._checks import check_period, check_positive
from ..robots.friction import FrictionModel
from ..design import analyze_second_order, unit_mass_gains
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.trajectories import quintic_segment
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, design_options, duration_or_default, held_command_motion, integrate_rk4

__all__ = ["FIGURE", "build", "diagram", "quintic_acceleration", "quintic_desired", "run"]

MASS = 2.0  # kg
DAMPING = 0.5  # N s/m, the joint's viscous friction
SEGMENT = (0.0, 2.0, 0.0, 1.0)  # t0, t1 [s], x0, x1 [m]
INITIAL_ERROR = 0.2  # m
MASS_SCALE = 1.2  # m^ / m of the mass-error run (the default of the mass_scale option)


def quintic_acceleration(t, t0=SEGMENT[0], t1=SEGMENT[1], x0=SEGMENT[2], x1=SEGMENT[3]):
    """x''_d of the rest-to-rest quintic x_d = x0 + (x1 - x0)(10 s^3 - 15 s^4 + 6 s^5), s = (t - t0)/T."""
    T = t1 - t0
    s = np.clip((np.asarray(t, dtype=float) - t0) / T, 0.0, 1.0)
    inside = (np.asarray(t) >= t0) & (np.asarray(t) <= t1)
    return np.where(inside, (x1 - x0) * (60 * s - 180 * s**2 + 120 * s**3) / T**2, 0.0)


def quintic_desired(t, t0=SEGMENT[0], t1=SEGMENT[1], x0=SEGMENT[2], x1=SEGMENT[3]):
    """(x_d, x'_d, x''_d) of the rest-to-rest quintic at the times ``t`` (held at x1 after t1)."""
    T = t1 - t0
    s = np.clip((np.asarray(t, dtype=float) - t0) / T, 0.0, 1.0)
    position = x0 + (x1 - x0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    velocity = (x1 - x0) * (30 * s**2 - 60 * s**3 + 30 * s**4) / T
    return position, velocity, quintic_acceleration(t, t0, t1, x0, x1)


def build(omega: float, zeta: float, *, mass_scale: float = 1.0, feedforward: bool = True,
          period: float | None = None):
    """The tracking loop of Fig 7.12.

    Args:
        omega, zeta: The servo's design (7.27, 7.28).
        mass_scale: s of the mass estimate m^ = s m.
        feedforward: Feed x''_d forward (7.35).
        period: The servo's sampling period T [s] (None: continuous).
    """
    label = "Fig 7.12 trajectory tracking"
    if mass_scale != 1.0:
        label += f" (m^ = {mass_scale:g} m)"
    if not feedforward:
        label += " (no feed-forward)"
    return build_one_dof_loop(
        name=label, controller="servo", plant_params=dict(mass=MASS, damping=DAMPING),
        omega=omega, zeta=zeta, mass_estimate=mass_scale * MASS, sampling_period=period,
        friction_estimate=FrictionModel(viscous=DAMPING), desired=quintic_segment(*SEGMENT),
        feedforward=feedforward)


_design = design_options(6.0, 1.0)  # omega [rad/s], zeta


def _mass_scale(mass_scale) -> float:
    """The mass-error run's m^ / m: the option, checked, or :data:`MASS_SCALE`."""
    return MASS_SCALE if mass_scale is None else check_positive("mass_scale", mass_scale)


def _period(period):
    """The servo's sampling period: the option, checked, or None (continuous)."""
    return None if period is None else check_period("period", period, owner="fig7_12")


def diagram(omega=None, zeta=None, mass_scale=None, period=None):
    """The Diagram of tracking with a perfect model, not simulated.

    ``omega``, ``zeta``, ``mass_scale``, ``period`` as in :func:`run`.
    """
    _mass_scale(mass_scale)
    return build(*_design(omega, zeta), period=_period(period)).diagram


def run(duration=None, omega=None, zeta=None, mass_scale=None, period=None) -> FigureRun:
    """Simulates tracking from zero and non-zero initial error, without feed-forward, with m^ = s m.

    Args:
        duration: Simulated time [s] (default 4 s; the quintic ends at 2 s).
        omega: Designed closed-loop frequency [rad/s] (default 6).
        zeta: Designed damping ratio (default 1).
        mass_scale: s = m^ / m of the mass-error run (default 1.2): its error follows (7.65).
        period: The servo's sampling period T [s] (default: continuous).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta, a period
            below the simulation's resolution.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    scale = _mass_scale(mass_scale)
    period = _period(period)
    kp1, kv1 = unit_mass_gains(omega, zeta)
    runs = {
        "tracking": (build(omega, zeta, period=period), 0.0),
        "initial_error": (build(omega, zeta, period=period), INITIAL_ERROR),
        "no_feedforward": (build(omega, zeta, feedforward=False, period=period), 0.0),
        "mass_error": (build(omega, zeta, mass_scale=scale, period=period), 0.0),
    }
    results, errors = {}, {}
    for key, (loop, e0) in runs.items():
        results[key] = loop.simulate(duration, positions=[SEGMENT[2] + e0], velocities=[0.0], **PRECISE)
        s, d = results[key]["state"], results[key]["desired"]
        errors[key] = (s.time, s["x"] - d["x_d"])

    t_break = (SEGMENT[1],)
    pred = {"initial_error": analyze_second_order(1.0, kv1, kp1).response(
        errors["initial_error"][0], INITIAL_ERROR, 0.0)}  # (7.37)
    t_rk, y = integrate_rk4(lambda t, e: np.array([e[1], -quintic_acceleration(t) - kv1 * e[1] - kp1 * e[0]]),
                            [0.0, 0.0], duration, 1e-3, breaks=t_break)
    pred["no_feedforward"] = (t_rk, y[:, 0])
    r = scale  # m^/m
    t_rk, y = integrate_rk4(
        lambda t, e: np.array([e[1], (r - 1.0) * quintic_acceleration(t) - r * (kv1 * e[1] + kp1 * e[0])]),
        [0.0, 0.0], duration, 1e-3, breaks=t_break)
    pred["mass_error"] = (t_rk, y[:, 0])

    def at(key):
        t, e = pred[key]
        return np.interp(errors[key][0], t, e)

    comparisons = [
        Comparison("max |e|, perfect model, zero initial error [m]", 1e-8,
                   float(np.max(np.abs(errors["tracking"][1]))), 0.0, "<", "7.37"),
        Comparison(f"max |e - closed form of (7.37)|, e(0) = {INITIAL_ERROR:g} m [m]", 0.0,
                   float(np.max(np.abs(errors["initial_error"][1] - pred["initial_error"]))), 1e-6,
                   "=", "7.37"),
        Comparison("max |e - RK4 of e'' + k'_v e' + k'_p e = -x''_d|, no feed-forward [m]", 0.0,
                   float(np.max(np.abs(errors["no_feedforward"][1] - at("no_feedforward")))), 1e-6,
                   "=", "7.35"),
        Comparison(f"max |e - RK4 of (7.65)|, m^ = {scale:g} m [m]", 0.0,
                   float(np.max(np.abs(errors["mass_error"][1] - at("mass_error")))), 1e-6, "=", "7.65"),
    ]

    if period is not None:  # each run against its exact motion under the held command
        comparisons = []
        for key, gain, feedforward in (("tracking", 1.0, 1.0), ("initial_error", 1.0, 1.0),
                                       ("no_feedforward", 1.0, 0.0), ("mass_error", scale, 1.0)):
            def command(x, v, t, feedforward=feedforward):
                xd, vd, ad = quintic_desired(t)
                return feedforward * ad - kv1 * (v - vd) - kp1 * (x - xd)

            t = errors[key][0]
            e0 = INITIAL_ERROR if key == "initial_error" else 0.0
            x = held_command_motion(t, command=command, period=period, x0=SEGMENT[2] + e0,
                                    gain=gain)
            pred[key] = (t, x - quintic_desired(t)[0])
            comparisons.append(Comparison(
                f"max |e - exact motion, command held every T = {period:g} s|, {key} [m]", 0.0,
                float(np.max(np.abs(errors[key][1] - pred[key][1]))), 1e-6, "=",
                "7.35, 7.65"))
        pred["initial_error"] = pred["initial_error"][1]

    def plot(fig):
        ax = fig.add_subplot(2, 1, 1)
        s, d = results["tracking"]["state"], results["tracking"]["desired"]
        plot_prediction(ax, d.time, d["x_d"], "desired quintic x_d(t)")
        plot_simulated(ax, s.time, s["x"], "x, perfect model", alpha=0.8)
        si = results["initial_error"]["state"]
        plot_simulated(ax, si.time, si["x"], f"x, e(0) = {INITIAL_ERROR:g} m")
        finish_axes(ax, "position x [m]", xlabel="", fontsize=7, loc="lower right",
                    title=f"m = {MASS:g} kg, b = {DAMPING:g} N s/m, omega = {omega:g} rad/s, zeta = {zeta:g}"
                    + ("" if period is None else f", servo sampled every T = {period:g} s"))
        ax = fig.add_subplot(2, 1, 2)
        labels = {"tracking": "perfect model", "initial_error": f"e(0) = {INITIAL_ERROR:g} m",
                  "no_feedforward": "no feed-forward x''_d", "mass_error": f"m^ = {scale:g} m"}
        for key, label in labels.items():
            plot_simulated(ax, errors[key][0], errors[key][1], f"e, {label}")
        plot_prediction(ax, errors["initial_error"][0], pred["initial_error"],
                        "predicted (7.37, 7.65)" if period is None else
                        f"predicted: command held every {period:g} s")
        for key in ("no_feedforward", "mass_error"):
            plot_prediction(ax, *pred[key], None)
        ax.axvline(SEGMENT[1], color="gray", linewidth=0.6)
        finish_axes(ax, "tracking error e = x - x_d [m]", fontsize=7, loc="upper right")

    loop = runs["tracking"][0]
    return FigureRun(diagram=loop.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(mass=MASS, damping=DAMPING, segment=SEGMENT, omega=omega, zeta=zeta,
                                kp_prime=kp1, kv_prime=kv1, initial_error=INITIAL_ERROR,
                                mass_scale=scale, sampling_period=period, **PRECISE))


FIGURE = register(Figure(
    name="fig7_12", number="7.12", title="Trajectory tracking with acceleration feed-forward",
    section="7.3.2", equations=("7.35", "7.36", "7.37", "7.65"),
    run=run, options=("omega", "zeta", "mass_scale", "period"), default_duration=4.0,
    min_duration=2.5, diagram=diagram,
    # The held servo is stable up to omega T = 1 (zeta = 1), at the default omega T = 0.17 s.
    ranges=(("period", 1e-4, 0.05),),
    blocks=("desired trajectory", "servo", "model-based portion", "plant")))
