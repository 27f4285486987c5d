# One loop's analysis as a report: poles against the design, margins, and its Bode and pole pictures.
"""The analysis of one closed-loop Diagram as data, text and pictures.

:func:`loop_report` linearizes the Diagram (see :mod:`drake_manip.analysis`)
and returns a JSON-ready dict: the closed-loop ``poles`` (list of [real,
imag]: s for a continuous loop, z for a discrete one of period ``dt``), their
``modes`` (omega_n, zeta, from s = ln(z) / dt when discrete), the ``design``
({omega, zeta}) read from the controller, the ``margins`` of the loop cut at
the plant's actuation ({gain_margin, phase_margin_deg, delay_margin_s,
gain_crossover_rad_s, phase_crossover_rad_s}; for several channels the one
with the least phase margin, all in ``channel_margins``).
:func:`write_loop_report` also draws ``bode.png`` and ``poles.png``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..analysis import design_check, loop_transfer, margins
from .loop_plots import plot_bode, plot_poles

__all__ = ["ANALYSIS_FILE", "loop_report", "report_text", "write_loop_report"]

ANALYSIS_FILE = "analysis.json"
"""The report's file name beside a figure's summary."""

_PNG_DPI = 110
"""Resolution of bode.png and poles.png; the figures are laid out at it too, so that tight_layout
and savefig measure the text once (matplotlib caches the metrics per resolution)."""


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


def loop_report(diagram, *, at=None, name: str | None = None) -> dict:
    """The loop's poles against its design, and its margins.

    Args:
        diagram: A closed-loop Diagram (or ControlLoop) with one MultibodyPlant.
        at: The operating point (see :func:`drake_manip.analysis.operating_context`).
        name: The loop's name in the report (default: the Diagram's).

    Returns:
        A dict with ``name``, ``dt`` (0 for continuous), ``poles``, ``modes``,
        ``design``, ``design_error``, ``margins``, ``channel_margins``; infinite
        or undefined margins are None.
    """
    check = design_check(diagram, at)
    per_channel = margins(diagram, at=at)
    worst = min(per_channel, key=lambda m: m.phase_margin_deg)
    label = name or getattr(getattr(diagram, "diagram", diagram), "get_name")()
    return dict(
        name=label,
        dt=check.dt,
        poles=[[float(p.real), float(p.imag)] for p in check.model_poles],
        modes=[dict(omega_n=_finite(r["omega_n"]), zeta=_finite(r["zeta"]),
                    design_omega=_finite(r.get("design_omega", math.nan)),
                    design_zeta=_finite(r.get("design_zeta", math.nan))) for r in check.rows()],
        design=None if check.design is None else check.design.as_dict(),
        design_error=_finite(check.max_error),
        margins={k: _finite(v) for k, v in worst.as_dict().items()},
        channel_margins=[{k: _finite(v) for k, v in m.as_dict().items()} for m in per_channel],
    )


def _num(x, fmt=".4g"):
    return "-" if x is None else format(x, fmt)


def report_text(report: dict) -> str:
    """The report as lines of text: one line per mode, then the margins."""
    lines = [f"loop '{report['name']}'" + (f" (discrete, T = {report['dt']:g} s)" if report["dt"] else "")]
    if report["design"] is not None:
        lines.append("  design: " + ", ".join(f"{k} = {v}" for k, v in report["design"].items()))
    lines.append("  closed-loop modes (omega_n [rad/s], zeta)  vs design:")
    for m in report["modes"]:
        d = (f"   design {_num(m['design_omega'])}, {_num(m['design_zeta'])}"
             if m["design_omega"] is not None else "")
        lines.append(f"    {_num(m['omega_n']):>10}, {_num(m['zeta']):>8}{d}")
    if report["design_error"] is not None:
        lines.append(f"  max |pole - design pole| = {report['design_error']:.3g}")
    for i, mg in enumerate(report["channel_margins"]):
        lines.append(f"  margins, channel {i}: gain {_num(mg['gain_margin'])}, "
                     f"phase {_num(mg['phase_margin_deg'])} deg at {_num(mg['gain_crossover_rad_s'])} rad/s, "
                     f"delay {_num(mg['delay_margin_s'])} s, phase crossover {_num(mg['phase_crossover_rad_s'])} rad/s")
    return "\n".join(lines)


def write_loop_report(diagram, folder, *, at=None, name: str | None = None) -> dict:
    """Writes ``analysis.json``, ``bode.png`` and ``poles.png`` into ``folder``.

    Args:
        diagram: The closed-loop Diagram (or ControlLoop).
        folder: The output folder (created).
        at: The operating point.
        name: The loop's name in the report.

    Returns:
        The report (see :func:`loop_report`) with ``files``: the written names.
    """
    from matplotlib.figure import Figure as PlotFigure

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    report = loop_report(diagram, at=at, name=name)
    check = design_check(diagram, at)
    L = loop_transfer(diagram, at=at, channel=0)
    m0 = margins(L)
    fig = PlotFigure(figsize=(7, 5.5), dpi=_PNG_DPI)
    plot_bode(fig, L, m0, title=f"loop transfer at the plant's actuation: {report['name']}")
    fig.tight_layout()
    fig.savefig(folder / "bode.png", dpi=_PNG_DPI)
    fig = PlotFigure(figsize=(6, 5.5), dpi=_PNG_DPI)
    plot_poles(fig, check, title=f"closed-loop poles: {report['name']}")
    fig.tight_layout()
    fig.savefig(folder / "poles.png", dpi=_PNG_DPI)
    report["files"] = ["bode.png", "poles.png", ANALYSIS_FILE]
    (folder / ANALYSIS_FILE).write_text(json.dumps(report, indent=2))
    return report
