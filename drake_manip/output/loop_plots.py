# Frequency-domain pictures of a loop: Bode with its margins marked, the pole map with the design, Nyquist.
"""Plots of a loop's linear model (matplotlib, no pyplot).

- :func:`plot_bode`: magnitude and phase of the loop transfer L(j omega), the
  gain crossover and the phase margin, the phase crossover and the gain margin
  marked; a discrete L is drawn up to its Nyquist frequency pi / T;
- :func:`plot_poles`: the closed-loop poles (x) and the design's (o), with
  lines of constant damping ratio; a discrete model's poles are drawn as
  s = ln(z) / T so that both sit in the s-plane;
- :func:`plot_nyquist`: L(j omega) in the complex plane around -1.
"""

from __future__ import annotations

import math

import control
import numpy as np
from matplotlib.patches import Circle

from ..analysis import DesignCheck, Margins

__all__ = ["plot_bode", "plot_nyquist", "plot_poles"]


def _frequencies(L, margins: Margins | None):
    marks = [w for w in ((margins.gain_crossover_rad_s, margins.phase_crossover_rad_s) if margins else ())
             if math.isfinite(w) and w > 0]
    poles = np.abs(np.asarray(control.poles(L), dtype=complex))
    if L.isdtime(strict=True):
        nyquist = math.pi / L.dt
        lo = min(marks + [nyquist]) / 1e3
        # Up to the Nyquist frequency, or a decade past the crossovers when a delay line's phase
        # would wind down by thousands of degrees before it.
        hi = min(nyquist * 0.999, 10 * max(marks)) if marks else nyquist * 0.999
        return np.logspace(math.log10(lo), math.log10(hi), 800)
    scale = [p for p in poles if p > 1e-9] + marks or [1.0]
    return np.logspace(math.log10(min(scale) / 100), math.log10(max(scale) * 100), 800)


def plot_bode(fig, L, margins: Margins | None = None, *, title: str = "loop transfer L"):
    """Bode plot of a SISO loop transfer with its margins marked.

    Args:
        fig: A matplotlib Figure (two axes are added).
        L: The loop transfer (``control`` LTI, SISO).
        margins: Its :class:`~drake_manip.analysis.Margins` (marked when given).
        title: The axes' title.

    Returns:
        The (magnitude, phase) axes.
    """
    w = _frequencies(L, margins)
    resp = L.frequency_response(w)
    mag = np.abs(np.squeeze(resp.complex))
    phase = np.degrees(np.unwrap(np.angle(np.squeeze(resp.complex))))
    # Start the phase within (-360, 0]: a loop with two integrators reads -180 deg at low frequency.
    phase -= 360.0 * math.ceil(phase[0] / 360.0 - 1e-9) if phase[0] > 0 else 0.0
    ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    ax_m.loglog(w, mag, linewidth=1.8)
    ax_m.axhline(1.0, color="0.4", linewidth=0.8, linestyle=":")
    ax_p.semilogx(w, phase, linewidth=1.8)
    ax_p.axhline(-180.0, color="0.4", linewidth=0.8, linestyle=":")
    if margins is not None:
        wc, wpc = margins.gain_crossover_rad_s, margins.phase_crossover_rad_s
        if math.isfinite(wc):
            for ax in (ax_m, ax_p):
                ax.axvline(wc, color="tab:green", linewidth=1.0, linestyle="--")
            ph = float(np.interp(wc, w, phase))
            ax_p.plot([wc, wc], [-180.0, ph], color="tab:green", linewidth=3)
            ax_p.annotate(f"PM = {margins.phase_margin_deg:.1f} deg\nat {wc:.3g} rad/s\n"
                          f"delay margin {margins.delay_margin_s:.3g} s", (wc, ph),
                          textcoords="offset points", xytext=(-8, -40), ha="right", fontsize=8,
                          color="tab:green")
        if math.isfinite(wpc):
            for ax in (ax_m, ax_p):
                ax.axvline(wpc, color="tab:red", linewidth=1.0, linestyle="--")
            g = float(np.interp(wpc, w, mag))
            ax_m.plot([wpc, wpc], [g, 1.0], color="tab:red", linewidth=3)
            ax_m.annotate(f"GM = {margins.gain_margin:.3g}\nat {wpc:.3g} rad/s", (wpc, g),
                          textcoords="offset points", xytext=(-8, 8), ha="right", fontsize=8,
                          color="tab:red")
    ax_m.set_ylabel("|L(j omega)|")
    ax_p.set_ylabel("arg L [deg]")
    ax_p.set_xlabel("omega [rad/s]" + (f" (Nyquist pi/T = {math.pi / L.dt:.3g})" if L.isdtime(strict=True) else ""))
    ax_m.set_title(title, fontsize=10)
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", alpha=0.3)
    return ax_m, ax_p


def plot_poles(fig, check: DesignCheck, *, title: str = "closed-loop poles"):
    """The measured closed-loop poles (x) and the design's (o) in the s-plane.

    Args:
        fig: A matplotlib Figure (one axes is added).
        check: A :class:`~drake_manip.analysis.DesignCheck`.
        title: The axes' title.

    Returns:
        The axes.
    """
    ax = fig.add_subplot(1, 1, 1)
    poles = check.poles[np.isfinite(check.poles)]
    design = check.design.poles if check.design is not None else np.zeros(0, dtype=complex)
    everything = np.concatenate([poles, design]) if poles.size or design.size else np.array([1j])
    r = 1.2 * max(float(np.max(np.abs(everything))), 1e-6)
    for zeta in (0.2, 0.5, 0.7, 0.9):
        angle = math.acos(zeta)
        for sign in (1, -1):
            ax.plot([0, -r * math.cos(angle)], [0, sign * r * math.sin(angle)], color="0.85", linewidth=0.8)
        ax.annotate(f"zeta {zeta:g}", (-r * math.cos(angle), r * math.sin(angle)), fontsize=7, color="0.5")
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.axvline(0.0, color="0.6", linewidth=0.8)
    ax.plot(poles.real, poles.imag, "x", markersize=9, markeredgewidth=2, label="closed loop (Drake, linearized)")
    if design.size:
        ax.plot(design.real, design.imag, "o", markersize=12, markerfacecolor="none", markeredgewidth=1.5,
                color="black", label=f"design ({_design_text(check)})")
    ax.set_xlim(-r, max(0.15 * r, 1.1 * float(np.max(poles.real)) if poles.size else 0.0))
    ax.set_ylim(-r, r)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s [rad/s]")
    if check.dt:
        title += f"\n(discrete, T = {check.dt:g} s: drawn as s = ln(z) / T)"
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return ax


def _design_text(check):
    d = check.design.as_dict()
    return ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {[round(x, 3) for x in v]}"
                     for k, v in d.items())


def plot_nyquist(fig, L, *, title: str = "Nyquist plot of L"):
    """L(j omega) for omega > 0 (solid) and its mirror (dotted), with the critical point -1.

    Args:
        fig: A matplotlib Figure (one axes is added).
        L: The SISO loop transfer.
        title: The axes' title.

    Returns:
        The axes.
    """
    ax = fig.add_subplot(1, 1, 1)
    w = _frequencies(L, None)
    h = np.squeeze(L.frequency_response(w).complex)
    keep = np.abs(h) < 50.0  # the integrators' arcs at omega -> 0 leave the picture
    ax.plot(h.real[keep], h.imag[keep], linewidth=1.8, label="omega > 0")
    ax.plot(h.real[keep], -h.imag[keep], linestyle=":", linewidth=1.2, label="omega < 0")
    ax.plot([-1.0], [0.0], "r+", markersize=14, markeredgewidth=2, label="-1")
    ax.add_patch(Circle((0, 0), 1.0, fill=False, color="0.7", linestyle="--"))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax
