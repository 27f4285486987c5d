# Fig 7.11: nonlinear model-based control of a mass with friction, f = m^ f' + b^(x') (7.29-7.34).
"""Nonlinear systems (section 7.3.1, Fig 7.11).

The mass with friction m x'' + b(x') = f (7.29), b viscous plus Coulomb (a
:class:`~drake_manip.robots.friction.JointFriction` block on the plant), is
controlled by the model-based portion f = alpha f' + beta with alpha = m^
(7.31), beta = b^(x') (7.32) and the unit-mass servo
f' = -k'_v x' - k'_p (x - x_d) (7.34).  With perfect estimates the closed loop is
the unit-mass system 1 x'' = f': the response is the unit-mass closed form
x'' + k'_v x' + k'_p (x - x_d) = 0 whatever the friction.

A second run leaves the friction out of the model-based portion (beta = 0):
then (7.33) gives x'' = (m^ f' - b(x')) / m, which is integrated independently
(fourth-order Runge-Kutta, numpy) as that run's prediction.

With a mass estimate m^ = s m (the ``mass_scale`` option) the compensated loop is
x'' = s f': the unit-mass closed form with s k'_v and s k'_p, frequency sqrt(s) omega.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_positive
from ..robots.friction import FrictionModel
from ..design import analyze_second_order, unit_mass_gains
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, design_options, duration_or_default, integrate_rk4

__all__ = ["FIGURE", "FRICTION", "build", "diagram", "run"]

MASS = 2.0  # kg
FRICTION = FrictionModel(viscous=0.8, coulomb=1.5, smoothing_velocity=1e-2)
"""The true friction b(x') = 0.8 x' + 1.5 tanh(x' / 0.01) [N]."""
GOAL = 1.0  # m
X0 = 0.0  # m


def build(omega: float, zeta: float, *, compensate_friction: bool = True, mass_scale: float = 1.0):
    """The loop of Fig 7.11: goal x_d, unit-mass servo, model-based portion, mass with friction.

    Args:
        omega, zeta: The servo's design (7.27, 7.28).
        compensate_friction: beta = b^(x') (7.32); False: beta = 0.
        mass_scale: s of the mass estimate m^ = s m.
    """
    return build_one_dof_loop(
        name="Fig 7.11 nonlinear control" + ("" if compensate_friction else " (beta = 0)"),
        controller="servo", plant_params=dict(mass=MASS), friction=FRICTION,
        omega=omega, zeta=zeta, mass_estimate=mass_scale * MASS,
        friction_estimate=FRICTION if compensate_friction else None, desired=GOAL)


_design = design_options(4.0, 0.7)  # omega [rad/s], zeta


def _mass_scale(mass_scale) -> float:
    """m^ / m: the option, checked, or 1 (a perfect estimate)."""
    return 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale)


def diagram(omega=None, zeta=None, mass_scale=None):
    """The Diagram of the friction-compensated loop, not simulated.

    ``omega``, ``zeta``, ``mass_scale`` as in :func:`run`.
    """
    return build(*_design(omega, zeta), mass_scale=_mass_scale(mass_scale)).diagram


def run(duration=None, omega=None, zeta=None, mass_scale=None) -> FigureRun:
    """Simulates the compensated and uncompensated loops; compares with their predictions.

    Args:
        duration: Simulated time [s] (default 4 s).
        omega: Designed closed-loop frequency [rad/s] (default 4).
        zeta: Designed damping ratio (default 0.7).
        mass_scale: s of the mass estimate m^ = s m (default 1).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    scale = _mass_scale(mass_scale)
    kp1, kv1 = unit_mass_gains(omega, zeta)  # (7.27, 7.28)
    loop = build(omega, zeta, mass_scale=scale)
    bare = build(omega, zeta, compensate_friction=False, mass_scale=scale)
    result = loop.simulate(duration, positions=[X0], velocities=[0.0], **PRECISE)
    result_bare = bare.simulate(duration, positions=[X0], velocities=[0.0], **PRECISE)
    s, sb = result["state"], result_bare["state"]
    # x'' = s f' (7.33 with m^ = s m, beta = b): the unit-mass closed form with s k'_v, s k'_p.
    x_unit = analyze_second_order(1.0, scale * kv1, scale * kp1).response(s.time, X0, 0.0, x_eq=GOAL)

    def uncompensated(t, y):  # (7.33) with beta = 0: m x'' + b(x') = m^ f'
        x, v = y
        f_prime = -kv1 * v - kp1 * (x - GOAL)
        b = FRICTION.viscous * v + FRICTION.coulomb * np.tanh(v / FRICTION.smoothing_velocity)
        return np.array([v, (scale * MASS * f_prime - b) / MASS])

    t_rk, y_rk = integrate_rk4(uncompensated, [X0, 0.0], duration, 2e-4)
    x_bare_pred = np.interp(sb.time, t_rk, y_rk[:, 0])
    comparisons = [
        Comparison("max |x - unit-mass closed form|, friction compensated [m]", 0.0,
                   float(np.max(np.abs(s["x"] - x_unit))), 1e-6, "=", "7.33, 7.34"),
        Comparison("max |x - (7.33) with beta = 0 (RK4, numpy)| [m]", 0.0,
                   float(np.max(np.abs(sb["x"] - x_bare_pred))), 1e-6, "=", "7.33"),
        Comparison("max |x - unit-mass closed form|, friction not compensated [m]", 1e-3,
                   float(np.max(np.abs(sb["x"] - np.interp(sb.time, s.time, x_unit)))), 0.0, ">",
                   "7.33"),
    ]

    def plot(fig):
        ax = fig.add_subplot(2, 1, 1)
        plot_simulated(ax, s.time, s["x"], "f = m^ f' + b^(x'): friction compensated")
        plot_simulated(ax, sb.time, sb["x"], "f = m^ f': friction not compensated (beta = 0)")
        plot_prediction(ax, s.time, x_unit, "unit-mass closed form x'' + k'_v x' + k'_p (x - x_d) = 0")
        plot_prediction(ax, t_rk, y_rk[:, 0], "(7.33) with beta = 0, RK4", color="gray")
        ax.axhline(GOAL, color="gray", linewidth=0.6)
        finish_axes(ax, "position x [m]", xlabel="", fontsize=7, loc="lower right",
                    title=(f"m = {MASS:g} kg, b(x') = {FRICTION.viscous:g} x' + {FRICTION.coulomb:g} "
                           f"tanh(x'/{FRICTION.smoothing_velocity:g}) N, omega = {omega:g} rad/s, "
                           f"zeta = {zeta:g}"))
        ax = fig.add_subplot(2, 1, 2)
        f, fb = result["force"], result_bare["force"]
        plot_simulated(ax, f.time, f["f"], "f, friction compensated")
        plot_simulated(ax, fb.time, fb["f"], "f, friction not compensated")
        plot_prediction(ax, s.time, scale * MASS * (-kv1 * s["xdot"] - kp1 * (s["x"] - GOAL))
                        + FRICTION.force(s["xdot"]), "m^ f' + b(x') along the unit-mass response")
        finish_axes(ax, "actuator force f [N]", fontsize=7, loc="upper right")

    return FigureRun(diagram=loop.diagram, results=dict(compensated=result, uncompensated=result_bare),
                     comparisons=comparisons, plot=plot,
                     notes=dict(mass=MASS, viscous=FRICTION.viscous, coulomb=FRICTION.coulomb,
                                smoothing_velocity=FRICTION.smoothing_velocity, goal=GOAL,
                                omega=omega, zeta=zeta, kp_prime=kp1, kv_prime=kv1,
                                mass_scale=scale, **PRECISE))


FIGURE = register(Figure(
    name="fig7_11", number="7.11", title="Nonlinear control of a mass with friction: f = m^ f' + b^(x')",
    section="7.3.1", equations=("7.29", "7.30", "7.31", "7.32", "7.33", "7.34"),
    run=run, options=("omega", "zeta", "mass_scale"), default_duration=4.0, min_duration=2.0,
    diagram=diagram,
    blocks=("goal x_d", "servo", "model-based portion", "plant", "friction b(x, x')")))
