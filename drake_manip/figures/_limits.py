# The gain-limit figures' shared parts: the step, the design band, the deviation, the plot.
"""What the gain-limit figures of section 7.4.1 (:mod:`~drake_manip.figures.gain_limits`,
:mod:`~drake_manip.figures.resonance_limit`) share: the unit step from rest, the design band and
the deviation from the design's response (7.22), a run kept when it diverges, and the two-panel plot.
"""

from __future__ import annotations

import numpy as np

from ..design import analyze_second_order
from ..loops import SimulationDiverged
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ._options import zeta_option

__all__ = ["DESIGN_BAND", "GOAL", "UNLIMITED", "deviation", "plot_limit", "simulate_to_divergence",
           "zeta_or_one"]

DESIGN_BAND = 0.1
"""Deviation from the design's response (fraction of the step) taken as "behaving as designed"."""

GOAL = 1.0  # step of the goal [m or rad], from rest at 0
# The chapter's loops are linear: no actuator saturation (MultibodyPlant clamps u to the effort limit).
UNLIMITED = dict(effort_limit=1e12)


def deviation(x, x_design, step=GOAL):
    """max |x - x_design| as a fraction of the step."""
    return float(np.max(np.abs(np.asarray(x) - x_design)) / abs(step))



def simulate_to_divergence(loop, duration, **kwargs):
    """Simulates; a diverging run returns what was logged until it stopped, and the error."""
    try:
        return loop.simulate(duration, positions=kwargs.pop("positions", None), **kwargs), None
    except SimulationDiverged as err:
        return err.result, err



def plot_limit(fig, runs, zeta, sweep, *, limit_label, variable, title, ylabel="position x [m]",
                stable_up_to=None, normalized=True):
    """The responses against the design (7.22) with damping ratio ``zeta`` (left) and the deviation
    against omega / limit (right)."""
    unit = analyze_second_order(1.0, 2 * zeta, 1.0)  # the design in normalized time omega t

    def design(tau):
        return unit.response(tau, 0.0, 0.0, x_eq=GOAL)

    ax = fig.add_subplot(1, 2, 1)
    if normalized:  # one design curve for every omega
        tau = np.linspace(0.0, 12.0, 600)
        plot_prediction(ax, tau, design(tau), "design (7.22)")
    for i, (r, item) in enumerate(runs.items()):
        t, x, omega = item["t"], item["x"], item["omega"]
        keep = omega * t <= 12.0 if normalized else np.ones(t.shape, dtype=bool)
        shown = np.where(np.abs(x[keep]) < 3.0 * GOAL, x[keep], np.nan)
        label = f"omega = {r:g} x limit = {omega:.3g} rad/s" + (" (diverged)" if item["diverged"] else "")
        plot_simulated(ax, (omega if normalized else 1.0) * t[keep], shown, label, alpha=0.85)
        if not normalized:
            plot_prediction(ax, t, design(omega * t), "design (7.22)" if i == 0 else None)
    ax.set_ylim(-0.6 * GOAL, 2.2 * GOAL)
    finish_axes(ax, ylabel, xlabel="normalized time omega t" if normalized else "time t [s]",
                fontsize=7, loc="upper right", title=title)
    ax = fig.add_subplot(1, 2, 2)
    ratios, deviation = sweep
    plot_prediction(ax, ratios, deviation, f"exact prediction ({variable})", color="gray")
    for r, item in runs.items():
        if item["deviation"] is not None:
            ax.plot(r, item["deviation"], "o", markersize=6, label=f"simulated, {r:g} x limit")
        elif item["diverged"]:  # no deviation to show: marked at the top of the axis
            when = item.get("diverged_at", float("nan"))
            ax.plot(r, 7.0, "x", markersize=8, markeredgewidth=2,
                    label=f"simulated, {r:g} x limit: diverged at t = {when:.3g} s")
    ax.axvline(1.0, color="C3", linewidth=1.0, label=limit_label)
    if stable_up_to is not None and np.isfinite(stable_up_to):
        ax.axvline(stable_up_to, color="C3", linestyle="--", linewidth=1.0,
                   label=f"stable up to {stable_up_to:.2f} x limit (exact poles)")
    ax.axhline(DESIGN_BAND, color="gray", linestyle=":", linewidth=1.0, label="10 % of the step")
    ax.set_yscale("log")
    ax.set_ylim(1e-3, 10.0)
    finish_axes(ax, "max |x - x_design| / step", xlabel="omega / limit", fontsize=7, loc="upper left",
                title="deviation from the design")



def zeta_or_one(zeta) -> float:
    """The damping-ratio option, checked, or the runs' 1."""
    return zeta_option(zeta, 1.0)

