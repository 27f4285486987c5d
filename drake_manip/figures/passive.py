# Fig 7.5-7.8: the passive mass-spring and mass-spring-damper, and the text's example m = 2, b = 4.8, k = 8.
"""Passive natural systems (section 7.2, Fig 7.5-7.8).

A mass m on a spring k with viscous friction b, m x'' + b x' + k x = 0 (7.4,
7.9), released from x(0) = x0 at rest, simulated as the ``prismatic_1dof``
MultibodyPlant (a ``PrismaticSpring`` and joint damping, no controller) for
the four kinds of response: undamped (b = 0, 7.7), oscillatory (the text's
example b = 4.8, 7.14), critically damped (b = 2 sqrt(k m), 7.11) and
overdamped (b = 4 sqrt(k m)).

Measured on the text's example, from the logged response alone: the damped
frequency omega_d from the zero crossings (pi / omega_d apart) and the damping
ratio zeta from the logarithmic decrement of successive extrema; the text
predicts omega_n = 2, zeta = 0.6, omega_d = 1.6.  Every run is compared with
the closed form of :func:`drake_manip.design.gains.analyze_second_order`.
"""

from __future__ import annotations

import math

import numpy as np

from ..design import analyze_second_order
from ..analysis.measurements import (crossing_times, damped_frequency, damping_ratio_from_extrema,
                            extrema)
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, duration_or_default

__all__ = ["EXAMPLE", "FIGURE", "KINDS", "build", "diagram", "run"]

EXAMPLE = dict(m=2.0, b=4.8, k=8.0)
"""The text's example (section 7.2.2)."""

X0 = 1.0  # initial stretch [m], released at rest


def _kinds(m, k):
    b_crit = 2.0 * math.sqrt(k * m)  # (7.11): b / m = 2 omega_n
    return {"undamped": 0.0, "oscillatory": EXAMPLE["b"], "critically damped": b_crit,
            "overdamped": 2.0 * b_crit}


KINDS = tuple(_kinds(EXAMPLE["m"], EXAMPLE["k"]))
"""The four runs, by the kind of their response."""


def build(b: float, *, m: float = EXAMPLE["m"], k: float = EXAMPLE["k"]):
    """The passive mass-spring-damper m x'' + b x' + k x = 0 as a diagram.

    Args:
        b: Viscous damping [N s/m].
        m: Mass [kg].
        k: Spring stiffness [N/m].

    Returns:
        The :class:`~drake_manip.loops.simulation.ControlLoop`.
    """
    return build_one_dof_loop(name=f"mass-spring-damper m={m:g} b={b:g} k={k:g}", controller=None,
                              plant_params=dict(mass=m, damping=b, stiffness=k))


def diagram():
    """The Diagram :func:`run` returns, built without simulating it.

    Returns:
        The Diagram of the text's example, m = 2, b = 4.8, k = 8.
    """
    return build(EXAMPLE["b"], m=EXAMPLE["m"], k=EXAMPLE["k"]).diagram


def run(duration=None) -> FigureRun:
    """Simulates the four kinds and measures omega_d and zeta of the text's example.

    Args:
        duration: Simulated time [s] of each run (default 10 s).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`; its Diagram is the text's example.

    Raises:
        ValueError: A non-positive duration.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    m, k = EXAMPLE["m"], EXAMPLE["k"]
    loops, results, predicted = {}, {}, {}
    comparisons = []
    equation = {"undamped": "7.7", "oscillatory": "7.14", "critically damped": "7.11, 7.13",
                "overdamped": "7.13"}
    for kind, b in _kinds(m, k).items():
        loop = build(b, m=m, k=k)
        result = loop.simulate(duration, positions=[X0], velocities=[0.0], **PRECISE)
        s = result["state"]
        analysis = analyze_second_order(m, b, k)
        predicted[kind] = analysis.response(s.time, X0, 0.0)
        loops[kind], results[kind.replace(" ", "_")] = loop, result
        comparisons.append(Comparison(
            f"max |x - closed form|, {kind} (zeta = {analysis.zeta:.3g}) [m]", 0.0,
            float(np.max(np.abs(s["x"] - predicted[kind]))), 1e-6, "=", equation[kind]))

    # The text's example, measured from its log alone.
    s = results["oscillatory"]["state"]
    zeros = crossing_times(s.time, s["x"])
    t_peak, x_peak = extrema(s.time, s["x"], s["xdot"])
    measured = {}
    if zeros.size >= 2:
        measured["omega_d"] = float(damped_frequency(zeros[:4]))
        comparisons.insert(0, Comparison("damped frequency omega_d, m=2 b=4.8 k=8 [rad/s]", 1.6,
                                         measured["omega_d"], 1e-4, "=", "7.14"))
    if x_peak.size >= 2:
        measured["zeta"] = float(damping_ratio_from_extrema(x_peak[:3]))
        comparisons.insert(1, Comparison("damping ratio zeta (logarithmic decrement)", 0.6,
                                         measured["zeta"], 1e-4, "=", "7.12"))
    su = results["undamped"]["state"]
    zeros_u = crossing_times(su.time, su["x"])
    if zeros_u.size >= 2:
        measured["omega_n"] = float(damped_frequency(zeros_u))
        comparisons.insert(2, Comparison("natural frequency omega_n, b = 0 [rad/s]", 2.0,
                                         measured["omega_n"], 1e-4, "=", "7.5"))

    def plot(fig):
        ax = fig.add_subplot(2, 1, 1)
        for kind, b in _kinds(m, k).items():
            sig = results[kind.replace(" ", "_")]["state"]
            plot_simulated(ax, sig.time, sig["x"], f"{kind}, b = {b:.3g} N s/m")
        t = results["oscillatory"]["state"].time
        for i, kind in enumerate(predicted):
            plot_prediction(ax, t, predicted[kind], "closed form (7.7, 7.14)" if i == 0 else None)
        ax.axhline(0.0, color="gray", linewidth=0.6)
        finish_axes(ax, "position x [m]", xlabel="", ncol=3, fontsize=7, loc="lower right",
                    title=f"m = {m:g} kg, k = {k:g} N/m, x(0) = {X0:g} m, released at rest")
        ax = fig.add_subplot(2, 1, 2)
        analysis = analyze_second_order(m, EXAMPLE["b"], k)
        c, _ = analysis.amplitude_phase(X0, 0.0)
        plot_simulated(ax, t, np.abs(s["x"]), "|x|, text's example b = 4.8 N s/m", color="C1")
        plot_prediction(ax, t, c * np.exp(-analysis.zeta * analysis.omega_n * t),
                        "envelope c exp(-zeta omega_n t), zeta = 0.6, omega_n = 2 (7.14)")
        if "omega_d" in measured and "zeta" in measured:
            ax.plot(t_peak[:3], np.abs(x_peak[:3]), "o", color="C3", markersize=4,
                    label=f"extrema: measured zeta = {measured['zeta']:.6f}")
            ax.plot(zeros[:4], np.full(min(4, zeros.size), 1e-6), "|", color="C3", markersize=10,
                    label=f"zero crossings: measured omega_d = {measured['omega_d']:.6f} rad/s")
        ax.set_yscale("log")
        ax.set_ylim(1e-7, 2.0)
        finish_axes(ax, "|x| [m] (log scale)", fontsize=7, loc="upper right")

    return FigureRun(diagram=loops["oscillatory"].diagram, results=results, comparisons=comparisons,
                     plot=plot, notes=dict(m=m, k=k, x0=X0, damping=_kinds(m, k), **PRECISE))


FIGURE = register(Figure(
    name="fig7_05", number="7.5-7.8",
    title="Passive mass-spring and mass-spring-damper responses (m = 2, b = 4.8, k = 8)",
    section="7.2", equations=("7.4", "7.5", "7.7", "7.9", "7.11", "7.12", "7.14"),
    run=run, options=(), default_duration=10.0, min_duration=6.0, diagram=diagram,
    blocks=("plant",)))
