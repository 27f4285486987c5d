# The pictures of a study: stability maps with analytic boundaries, metrics against a parameter, histograms.
"""Plots of a study's table (matplotlib).

- :func:`plot_stability_map`: the runs of two swept parameters as cells,
  stable / not stable / diverged, with the scenario's analytic boundaries
  (e.g. the held servo's exact boundary and the rule omega_s / 5) drawn over;
- :func:`plot_metric`: a metric against one swept parameter;
- :func:`plot_histograms`: the metrics of a Monte Carlo study;
- :func:`write_plots`: the pictures a study's parameters call for, as PNG.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: E402

__all__ = ["plot_histograms", "plot_metric", "plot_stability_map", "write_plots"]

_STATES = ListedColormap(["#7f1d1d", "#f59e0b", "#16a34a"])  # diverged, not stable, stable


def _is_geometric(values) -> bool:
    v = np.sort(np.asarray(values, dtype=float))
    if v.size < 3 or np.any(v <= 0):
        return False
    r = v[1:] / v[:-1]
    d = np.diff(v)
    return bool(np.ptp(r) < 1e-6 * r.mean() and np.ptp(d) > 1e-6 * d.mean())


def _edges(values, log):
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    if log:
        lv = np.log(v)
        mids = 0.5 * (lv[1:] + lv[:-1])
        return np.exp(np.concatenate([[lv[0] - (mids[0] - lv[0])], mids, [lv[-1] + (lv[-1] - mids[-1])]]))
    mids = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mids[0] - v[0])], mids, [v[-1] + (v[-1] - mids[-1])]])


def _label(study, name):
    unit = study.scenario.parameter(name).unit
    return f"{name} [{unit}]" if unit and unit != "1" else name


def plot_stability_map(ax, study, table, x: str, y: str, *, metric=None, title=None):
    """Cells of (x, y): stable, not stable, diverged (the share of stable runs over the other
    parameters decides a cell), or the mean of ``metric``; and the scenario's analytic boundaries.

    Args:
        ax: A matplotlib Axes.
        study: The :class:`~drake_manip.studies.Study`.
        table: Its table.
        x, y: Two swept parameters.
        metric: A metric to show instead of the stability (with a colour bar).
        title: The Axes title (default: the scenario and the fixed values).
    """
    xs, ys = np.unique(table[x].astype(float)), np.unique(table[y].astype(float))
    state = np.where(table["stable"].astype(bool), 2.0,
                     np.where(table["diverged"].astype(bool), 0.0, 1.0))
    column = "_state" if metric is None else metric
    grid = (table.assign(_state=state).astype({column: float})
            .pivot_table(index=y, columns=x, values=column, aggfunc="mean", dropna=False)
            .reindex(index=ys, columns=xs).to_numpy())
    logx, logy = _is_geometric(xs), _is_geometric(ys)
    if metric is None:
        ax.pcolormesh(_edges(xs, logx), _edges(ys, logy), np.rint(grid), cmap=_STATES, vmin=0,
                      vmax=2, shading="flat", alpha=0.85)
    else:
        mesh = ax.pcolormesh(_edges(xs, logx), _edges(ys, logy), grid, cmap="viridis",
                             shading="flat")
        ax.figure.colorbar(mesh, ax=ax, label=metric)
    for axis, log in ((ax.xaxis, logx), (ax.yaxis, logy)):
        if log:
            (ax.set_xscale if axis is ax.xaxis else ax.set_yscale)("log")
            axis.set_major_formatter(ScalarFormatter())
            axis.set_minor_formatter(NullFormatter())
    values = {p.name: table[p.name].iloc[0] for p in study.scenario.parameters}
    values[f"{x}_range"] = (xs.min(), xs.max())
    values[f"{y}_range"] = (ys.min(), ys.max())
    styles = ["-", "--", ":"]
    for k, (label, bx, by) in enumerate(study.scenario.boundaries(x, y, values)):
        ax.plot(bx, by, color="black", linestyle=styles[k % 3], linewidth=1.6, label=label)
    ax.set_xlim(_edges(xs, logx)[[0, -1]])
    ax.set_ylim(_edges(ys, logy)[[0, -1]])
    handles = [] if metric is not None else [
        Patch(color=_STATES(2), label="stable"), Patch(color=_STATES(1), label="not stable"),
        Patch(color=_STATES(0), label="diverged")]
    lines, _ = ax.get_legend_handles_labels()
    ax.legend(handles=lines + handles, fontsize=7, loc="best", framealpha=0.9)
    ax.set_xlabel(_label(study, x))
    ax.set_ylabel(_label(study, y))
    fixed = ", ".join(f"{n} = {values[n]:g}" for n in study.params
                      if n not in (x, y) and isinstance(values[n], float))
    ax.set_title(title or f"{study.scenario.name}" + (f" ({fixed})" if fixed else ""), fontsize=9)


def plot_metric(ax, study, table, x: str, metric: str):
    """``metric`` of every run against the swept parameter ``x``."""
    xs = table[x].astype(float)
    ax.plot(xs, table[metric].astype(float), "o", markersize=4)
    if _is_geometric(np.unique(xs)):
        ax.set_xscale("log")
    ax.set_xlabel(_label(study, x))
    ax.set_ylabel(metric)
    ax.grid(True, alpha=0.3)


def plot_histograms(fig, table, metrics):
    """One histogram per metric (its finite values) in ``fig``."""
    for k, m in enumerate(metrics):
        ax = fig.add_subplot(1, len(metrics), k + 1)
        v = table[m].astype(float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=max(5, min(30, int(np.sqrt(max(v.size, 1))) * 2)), color="C0", alpha=0.8)
        ax.set_xlabel(m, fontsize=8)
        ax.set_ylabel("runs", fontsize=8)
        ax.tick_params(labelsize=7)


_CURVES = ("steady_state_error", "overshoot", "settling_time", "peak_torque")
_HISTOGRAMS = ("steady_state_error", "overshoot", "peak_torque", "rms_tracking_error")


def write_plots(study, table, out, *, metric=None) -> list[Path]:
    """The study's pictures in ``out``: ``stability_map.png`` (two or more swept parameters;
    ``metric`` shows that metric instead of the stability), ``metrics.png`` (one),
    ``histograms.png`` (a Monte Carlo study: the sampled parameters and the metrics that have
    values)."""
    out = Path(out)
    paths = []
    swept = study.swept
    if len(swept) >= 2:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        plot_stability_map(ax, study, table, swept[0], swept[1], metric=metric)
        paths.append(out / "stability_map.png")
    elif len(swept) == 1:
        fig = plt.figure(figsize=(9, 5.5))
        for k, m in enumerate(_CURVES):
            plot_metric(fig.add_subplot(2, 2, k + 1), study, table, swept[0], m)
        paths.append(out / "metrics.png")
    else:
        fig = None
    if fig is not None:
        fig.tight_layout()
        fig.savefig(paths[-1], dpi=110)
        plt.close(fig)
    if study.sampled or study.samples > 1:
        shown = list(study.sampled) + [m for m in _HISTOGRAMS
                                       if np.isfinite(table[m].astype(float)).any()]
        fig = plt.figure(figsize=(2.8 * len(shown), 3.2))
        plot_histograms(fig, table, shown)
        fig.suptitle(f"{study.scenario.name}: {len(table)} Monte Carlo runs "
                     f"({', '.join(f'{n} = {study.params[n].spec()}' for n in study.sampled)})",
                     fontsize=9)
        fig.tight_layout()
        fig.savefig(out / "histograms.png", dpi=110)
        plt.close(fig)
        paths.append(out / "histograms.png")
    return paths
