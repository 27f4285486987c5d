# One plot style for the chapter's figures: simulated responses against the chapter's predictions.
"""Shared matplotlib style of the figures.

A simulated response is a solid line, the chapter's prediction (a closed
form, or an independent numerical solution of the chapter's equation) a
dashed black line over it, so that agreement shows as one line and any
difference as two.  Axes carry the quantity and its unit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PREDICTED_STYLE", "finish_axes", "plot_prediction", "plot_simulated", "time_label"]

PREDICTED_STYLE = dict(color="black", linestyle="--", linewidth=1.1, zorder=3)
"""Line style of predictions."""

time_label = "time t [s]"


def plot_simulated(ax, t, y, label, **style):
    """Draws a simulated signal (solid) and returns its line.

    Args:
        ax: The matplotlib Axes.
        t: Sample times [s].
        y: Values, one per time.
        label: The legend's text.
        **style: Matplotlib line options.
    """
    (line,) = ax.plot(np.asarray(t), np.asarray(y), linewidth=1.8, label=label, **style)
    return line


def plot_prediction(ax, t, y, label="prediction", **style):
    """Draws a prediction (dashed black unless ``style`` says otherwise) and returns its line.

    Args:
        ax: The matplotlib Axes.
        t: Times [s].
        y: Predicted values, one per time.
        label: The legend's text.
        **style: Matplotlib line options over :data:`PREDICTED_STYLE`.
    """
    merged = dict(PREDICTED_STYLE)
    merged.update(style)
    (line,) = ax.plot(np.asarray(t), np.asarray(y), label=label, **merged)
    return line


def finish_axes(ax, ylabel, xlabel=time_label, *, legend=True, title=None, **legend_options):
    """Labels, grid and legend.

    Args:
        ax: The matplotlib Axes.
        ylabel: The y axis' label.
        xlabel: The x axis' label (default: time [s]).
        legend: Draw the legend.
        title: The axes' title, if any.
        **legend_options: Options of ``ax.legend`` (fontsize, loc, ...).
    """
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    if legend:
        options = dict(fontsize=8, loc="best")
        options.update(legend_options)
        ax.legend(**options)
