# Fig 7.9: goal control of a mass with PD, f = -k_p (x - x_d) - k_v x' (7.20-7.26).
"""Passive-behaviour goal control (section 7.3, Fig 7.9 and 7.10).

The 1-DOF prismatic robot m x'' = f is moved from x0 = 0 to the goal x_d by
the PD law f = -k_p (x - x_d) - k_v x' (7.20) with gains designed for a
closed-loop frequency omega and damping ratio zeta, k_p = m omega^2,
k_v = 2 m zeta omega (7.25, 7.26).  The closed loop is
x'' + 2 zeta omega x' + omega^2 x = omega^2 x_d (7.22).  A second run keeps only
the spring k_p (7.16): the conservative closed loop oscillates about x_d for
ever, stable but not asymptotically stable.

Compared: the response with the closed form of (7.22); omega and zeta measured
from the response (zero crossings about x_d and the logarithmic decrement,
when zeta < 1); the poles of the linearized closed loop (Drake's
``Linearize`` of the whole Diagram, converted to AutoDiffXd) with
-zeta omega +- i omega sqrt(1 - zeta^2).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from ..design import analyze_second_order, physical_gains, pole_tolerance
from ..analysis.measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema,
                            extrema)
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, design_options, duration_or_default

__all__ = ["FIGURE", "build", "closed_loop_poles", "design_poles", "diagram", "log_period", "run"]

MASS = 2.0  # kg
GOAL = 1.0  # m
X0 = 0.0  # m


def log_period(omega: float) -> float:
    """The sample period of the figure's logs [s]: 50 samples per radian of the closed loop.

    omega h = 0.02 keeps the local-cubic reads of the zero crossings and extrema
    (:mod:`~drake_manip.analysis.measurements`) within about 1e-7 of omega and zeta, and the
    integrator's steps (which end on every sample) short enough for the spring-only energy
    (7.15) to stay within 1e-7 J of constant over 6 s, a tenth of its tolerance, for omega up
    to 20 rad/s.  Held between 1 ms and 5 ms: the chapter's omega = 4 rad/s is logged every
    5 ms (600 samples in 3 s).

    Args:
        omega: The closed-loop frequency [rad/s].
    """
    return min(5e-3, max(1e-3, 0.02 / omega))


def build(omega: float, zeta: float, *, mass: float = MASS, goal: float = GOAL, spring_only=False):
    """The PD goal loop of Fig 7.9 (``spring_only``: k_v = 0, the loop of 7.16), logged every
    :func:`log_period` ``(omega)``.

    Both loops are built from Drake's C++ blocks (``primitives=True``: a simulation step costs
    no Python call); the loop analysis reads the design from the ``PD controller`` gain
    [-k_p, -k_v, k_p, k_v] (:func:`~drake_manip.analysis.design_check.design_of`).

    Args:
        omega: Designed closed-loop frequency [rad/s].
        zeta: Designed damping ratio.
        mass: The mass m [kg].
        goal: The goal x_d [m].
        spring_only: Keep only the spring k_p (k_v = 0).
    """
    if spring_only:
        kp, _ = physical_gains(mass, omega, zeta)  # (7.25)
        return build_one_dof_loop(name="Fig 7.9 spring only (7.16)", controller="pd",
                                  plant_params=dict(mass=mass), kp=kp, kv=0.0, desired=goal,
                                  primitives=True, log_period=log_period(omega))
    return build_one_dof_loop(name="Fig 7.9 simple goal control", controller="pd",
                              plant_params=dict(mass=mass), omega=omega, zeta=zeta, desired=goal,
                              primitives=True, log_period=log_period(omega))


def closed_loop_poles(loop, goal: float = GOAL) -> np.ndarray:
    """Eigenvalues of Drake's ``Linearize`` of the whole closed loop at rest at the goal."""
    context = loop.create_context(positions=[goal], velocities=[0.0])
    linear = Linearize(loop.diagram, context, InputPortSelection.kNoInput,
                       OutputPortSelection.kNoOutput)
    return np.sort_complex(np.linalg.eigvals(linear.A()))


def design_poles(omega: float, zeta: float) -> np.ndarray:
    """-zeta omega +- omega sqrt(zeta^2 - 1), i.e. -zeta omega +- i omega sqrt(1 - zeta^2) for zeta < 1."""
    root = np.sqrt(complex(zeta**2 - 1.0))
    return np.sort_complex(np.array([-zeta * omega + omega * root, -zeta * omega - omega * root]))


_design = design_options(4.0, 0.5)  # omega [rad/s], zeta


def diagram(omega=None, zeta=None):
    """The Diagram of the PD goal loop, not simulated.

    ``omega``, ``zeta`` as in :func:`run`.
    """
    return build(*_design(omega, zeta)).diagram


def run(duration=None, omega=None, zeta=None) -> FigureRun:
    """Simulates the PD goal response and the spring-only response; compares with (7.16, 7.22).

    Args:
        duration: Simulated time [s] (default 6 s).
        omega: Designed closed-loop frequency [rad/s] (default 4).
        zeta: Designed damping ratio (default 0.5).

    Raises:
        ValueError: A non-positive duration or omega, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    loop = build(omega, zeta)
    spring = build(omega, zeta, spring_only=True)
    kp, kv = loop.info["kp"], loop.info["kv"]
    result = loop.simulate(duration, positions=[X0], velocities=[0.0], **PRECISE)
    result_spring = spring.simulate(duration, positions=[X0], velocities=[0.0], **PRECISE)
    s, sp = result["state"], result_spring["state"]
    closed = analyze_second_order(MASS, kv, kp)  # m x'' + k_v x' + k_p x = k_p x_d (7.21)
    x_pred = closed.response(s.time, X0, 0.0, x_eq=GOAL)
    x_spring = analyze_second_order(MASS, 0.0, kp).response(sp.time, X0, 0.0, x_eq=GOAL)

    comparisons = [
        Comparison("max |x - closed form (7.22)| [m]", 0.0, float(np.max(np.abs(s["x"] - x_pred))),
                   1e-6, "=", "7.22"),
        Comparison("max |x - closed form|, spring only k_v = 0 [m]", 0.0,
                   float(np.max(np.abs(sp["x"] - x_spring))), 1e-6, "=", "7.16"),
    ]
    measured = {}
    if zeta < 1.0:
        zeros = crossing_times(s.time, s["x"], GOAL)
        _, peaks = extrema(s.time, s["x"], s["xdot"])
        if zeros.size >= 2 and peaks.size >= 2:
            wd = damped_frequency(zeros[:4])
            z = damping_ratio_from_extrema(peaks[:3], GOAL)
            measured = dict(omega=float(wd / math.sqrt(1.0 - z**2)), zeta=float(z))
            comparisons += [
                Comparison("closed-loop frequency omega from the response [rad/s]", omega,
                           measured["omega"], 1e-4, "=", "7.23"),
                Comparison("closed-loop damping ratio zeta from the response", zeta,
                           measured["zeta"], 1e-4, "=", "7.24"),
            ]
    poles = closed_loop_poles(loop)
    expected = design_poles(omega, zeta)
    comparisons.append(Comparison("max |pole of Linearize(closed loop) - design pole| [rad/s]", 0.0,
                                  float(np.max(np.abs(poles - expected))),
                                  pole_tolerance(omega, zeta), "=", "7.22-7.24"))
    energy_drift = float(np.ptp(0.5 * MASS * sp["xdot"]**2 + 0.5 * kp * (sp["x"] - GOAL)**2))
    comparisons.append(Comparison("spring only: variation of K + V_d (7.15) [J]", 0.0, energy_drift,
                                  1e-6, "=", "7.15, 7.16"))

    def plot(fig):
        ax = fig.add_subplot(1, 2, 1)
        plot_simulated(ax, s.time, s["x"], f"PD: k_p = {kp:.3g} N/m, k_v = {kv:.3g} N s/m")
        plot_simulated(ax, sp.time, sp["x"], "spring only: k_v = 0", alpha=0.7)
        plot_prediction(ax, s.time, x_pred, "closed form (7.22)")
        plot_prediction(ax, sp.time, x_spring, "closed form (7.16)", color="gray")
        ax.axhline(GOAL, color="gray", linewidth=0.6)
        finish_axes(ax, "position x [m]", fontsize=7, loc="lower right",
                    title=f"m = {MASS:g} kg, omega = {omega:g} rad/s, zeta = {zeta:g}")
        ax = fig.add_subplot(1, 2, 2)
        ax.plot(expected.real, expected.imag, "o", markersize=10, markerfacecolor="none",
                color="black", label="design -zeta omega +- i omega sqrt(1 - zeta^2)")
        ax.plot(poles.real, poles.imag, "x", color="C0", markersize=8, label="Linearize(closed loop)")
        ax.axvline(0.0, color="gray", linewidth=0.6)
        ax.axhline(0.0, color="gray", linewidth=0.6)
        ax.set_xlim(-2.2 * omega, 0.5 * omega)
        ax.set_ylim(-1.2 * omega, 1.2 * omega)
        finish_axes(ax, "Im s [rad/s]", xlabel="Re s [rad/s]", fontsize=7, loc="lower left",
                    title="closed-loop poles")

    return FigureRun(diagram=loop.diagram, results=dict(pd=result, spring_only=result_spring),
                     comparisons=comparisons, plot=plot,
                     notes=dict(mass=MASS, goal=GOAL, x0=X0, omega=omega, zeta=zeta, kp=kp, kv=kv,
                                poles=[str(p) for p in poles], measured=measured,
                                log_period=log_period(omega), **PRECISE))


FIGURE = register(Figure(
    name="fig7_09", number="7.9", title="Simple goal control with PD (passive behaviour)",
    section="7.3", equations=("7.15", "7.16", "7.20", "7.21", "7.22", "7.23", "7.24", "7.25", "7.26"),
    run=run, options=("omega", "zeta"), default_duration=6.0, min_duration=2.0, diagram=diagram,
    blocks=("goal x_d", "PD controller", "plant")))
