# One plot style for the chapter's figures: simulated responses against the chapter's predictions.
"""Shared matplotlib style of the figures.

A simulated response is a solid line, the chapter's prediction (a closed
form, or an independent numerical solution of the chapter's equation) a
dashed black line over it, so that agreement shows as one line and any
difference as two.  Axes carry the quantity and its unit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LEGEND_FONTSIZE", "PREDICTED_STYLE", "finish_axes", "outside_legend", "plot_prediction", "plot_simulated", "time_label"]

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


LEGEND_FONTSIZE = 8
"""The smallest legend text [pt]."""

_BELOW_X_LABEL = 32.0
"""Distance [pt] from the axes' bottom edge to the legend: below the tick labels and x label."""


def outside_legend(ax, *, fontsize=LEGEND_FONTSIZE, loc=None, **options):
    """The legend of ``ax`` under its x label, outside the data; returns it.

    Args:
        ax: The matplotlib Axes.
        fontsize: Text size [pt]; at least :data:`LEGEND_FONTSIZE`.
        loc: Ignored (the legend is always under the axes); accepted so that a
            matplotlib location can be passed through.
        **options: Further options of ``ax.legend`` (ncol, title, ...).
    """
    from matplotlib.transforms import ScaledTranslation

    size = max(float(fontsize), LEGEND_FONTSIZE) if isinstance(fontsize, (int, float)) else LEGEND_FONTSIZE
    options.setdefault("title_fontsize", size)
    below = ax.transAxes + ScaledTranslation(0.0, -_BELOW_X_LABEL / 72.0, ax.figure.dpi_scale_trans)
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below,
                     borderaxespad=0.0, fontsize=size, frameon=False, **options)


def finish_axes(ax, ylabel, xlabel=time_label, *, legend=True, title=None, **legend_options):
    """Labels, grid and a legend outside the data (:func:`outside_legend`).

    Args:
        ax: The matplotlib Axes.
        ylabel: The y axis' label.
        xlabel: The x axis' label (default: time [s]).
        legend: Draw the legend.
        title: The axes' title, if any.
        **legend_options: Options of :func:`outside_legend` (loc, fontsize, ncol, ...).
    """
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    if legend and ax.get_legend_handles_labels()[0]:
        outside_legend(ax, **legend_options)
