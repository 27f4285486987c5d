# Gain, phase and delay margins of a loop transfer, per channel of a multi-joint loop.
"""Stability margins of a loop, on python-control's ``stability_margins``.

For a loop transfer L (negative feedback, see
:func:`~drake_manip.analysis.linearization.loop_transfer`):

- the gain margin is 1 / |L(j omega_pc)| at the phase crossover omega_pc
  (phase -180 deg), infinite when the phase never crosses -180 deg;
- the phase margin is 180 deg + arg L(j omega_c) at the gain crossover
  omega_c (|L| = 1);
- the delay margin is the phase margin in radians over omega_c: the pure delay
  that would bring the loop to the stability boundary.

For the unit mass under PD, L(s) = (k'_v s + k'_p) / s^2: omega_c solves
omega_c^4 = k'_v^2 omega_c^2 + k'_p^2 and the phase margin is
atan(k'_v omega_c / k'_p).  A discrete-time L (a sampled or delayed loop) is
evaluated on the unit circle, up to the Nyquist frequency pi / T.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass

import control
import numpy as np
from pydrake.systems.framework import Diagram

from ..loops import ControlLoop
from .linearization import loop_transfer

__all__ = ["Margins", "margins"]

# A "phase crossover" where |L| passes this is the phase of an integrator pair at omega -> 0
# approaching -180 deg, not a crossing.
_INTEGRATOR_GAIN = 1e6


@dataclass(frozen=True)
class Margins:
    """Stability margins of one loop (one channel).

    Args:
        gain_margin: 1 / |L| at the phase crossover (inf: none).
        phase_margin_deg: 180 + arg L at the gain crossover [deg] (inf: no crossover).
        delay_margin_s: The added delay that makes the loop marginally stable [s].
        gain_crossover_rad_s: omega_c, |L(j omega_c)| = 1 [rad/s] (nan: none).
        phase_crossover_rad_s: omega_pc, arg L = -180 deg [rad/s] (nan: none).
        channel: The channel cut (None for a given SISO transfer).
    """

    gain_margin: float
    phase_margin_deg: float
    delay_margin_s: float
    gain_crossover_rad_s: float
    phase_crossover_rad_s: float
    channel: int | None = None

    def as_dict(self) -> dict:
        """The margins as plain floats (JSON writes inf and nan as null through the CLI)."""
        return {k: v for k, v in asdict(self).items() if k != "channel"}

    @property
    def stable(self) -> bool:
        """The closed loop is stable by these margins (both positive)."""
        return self.gain_margin > 1.0 and self.phase_margin_deg > 0.0


def _closed_loop_stable(L) -> bool:
    poles = np.asarray(control.poles(control.feedback(L, 1)), dtype=complex)
    if L.isdtime(strict=True):
        return bool(np.all(np.abs(poles) < 1.0))
    return bool(np.all(poles.real < 0))


def _siso_margins(L, channel=None) -> Margins:
    if L.ninputs != 1 or L.noutputs != 1:
        raise ValueError(f"L must be single-input single-output, got {L.noutputs} x {L.ninputs}")
    with warnings.catch_warnings():
        # A long delay line makes the polynomial method ill-conditioned; python-control then
        # falls back to the frequency-response method and says so.
        warnings.simplefilter("ignore")
        gm, pm, _, wpc, wgc, _ = control.stability_margins(L, returnall=True)
    gm, pm, wpc, wgc = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (gm, pm, wpc, wgc))
    keep = np.isfinite(gm) & (gm > 1.0 / _INTEGRATOR_GAIN) & np.isfinite(wpc) & (wpc > 0)
    gm, wpc = gm[keep], wpc[keep]
    if L.isdtime(strict=True):
        # The Nyquist frequency pi / T, where a real negative L(-1) is a phase crossover.
        at_nyquist = complex(np.squeeze(L(-1.0)))
        if np.isfinite(at_nyquist) and at_nyquist.real < 0 and abs(at_nyquist.imag) < 1e-12 * abs(at_nyquist):
            gm = np.append(gm, 1.0 / abs(at_nyquist))
            wpc = np.append(wpc, math.pi / L.dt)
    if gm.size:
        i = int(np.argmin(np.abs(np.log(gm))))  # the crossover closest to instability
        gain_margin, phase_crossover = float(gm[i]), float(wpc[i])
    else:
        gain_margin, phase_crossover = math.inf, math.nan
    keep = np.isfinite(pm) & np.isfinite(wgc) & (wgc > 0)
    pm, wgc = pm[keep], wgc[keep]
    if not pm.size:
        return Margins(gain_margin, math.inf, math.inf, math.nan, phase_crossover, channel)
    # Phase margins wrapped to (-180, 180]; in a stable loop a negative one is the lag still
    # left before -180 deg (a collocated resonance lifts the phase above 0): add 360 deg.
    pm = (pm + 180.0) % 360.0 - 180.0
    if _closed_loop_stable(L):
        pm = np.where(pm < 0, pm + 360.0, pm)
    i = int(np.argmin(pm))
    delays = np.where(pm > 0, np.deg2rad(pm) / wgc, 0.0)
    return Margins(gain_margin, float(pm[i]), float(np.min(delays)), float(wgc[i]), phase_crossover,
                   channel)


def margins(loop, *, break_at=None, at=None, pade=None):
    """Gain, phase and delay margins with their crossover frequencies.

    Args:
        loop: A SISO ``control`` LTI system (the loop transfer L itself), or a
            :class:`~drake_manip.loops.ControlLoop` or Diagram: then the loop is
            cut at ``break_at`` (default: the plant's actuation) one channel at
            a time, the other channels closed, and each channel's margins are
            returned.
        break_at, at, pade: As :func:`~drake_manip.analysis.linearization.loop_transfer`.

    Returns:
        A :class:`Margins` for an LTI system, a list of them (one per channel) for a loop.

    Raises:
        ValueError: A MIMO LTI system (give the loop to get per-channel margins).
        TypeError: ``loop`` of another kind.

    Example:
        >>> L = control.tf([2 * 0.7 * 5.0, 25.0], [1, 0, 0])
        >>> margins(L).phase_margin_deg  # 65.16
    """
    if isinstance(loop, control.LTI):
        if break_at is not None or at is not None or pade is not None:
            raise ValueError("break_at, at and pade apply to a loop, not to a given transfer")
        return _siso_margins(loop)
    if not isinstance(loop, (ControlLoop, Diagram)):
        raise TypeError(f"loop must be a control LTI system, a ControlLoop or a Diagram, "
                        f"got {type(loop).__name__}")
    full = loop_transfer(loop, break_at, at=at, pade=pade)
    out = []
    for k in range(full.ninputs):
        L = full if full.ninputs == 1 else loop_transfer(loop, break_at, at=at, channel=k, pade=pade)
        out.append(_siso_margins(L, channel=k))
    return out
