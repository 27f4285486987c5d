# Legends beside the data and results drawn with their labels and units, checked on figure objects.
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from drake_manip.loops.simulation import Signal, SimulationResult
from drake_manip.output.plotting import LEGEND_FONTSIZE, finish_axes, plot_prediction, plot_simulated

T = np.linspace(0.0, 2.0, 201)
STATE = Signal(T, np.column_stack([np.sin(T), np.cos(T)]), ("x", "xdot"))
FORCE = Signal(T, (3.0 * T)[:, None], ("f",))


def overlaps(a, b):
    return not (a.x1 <= b.x0 or b.x1 <= a.x0 or a.y1 <= b.y0 or b.y1 <= a.y0)


@pytest.mark.parametrize("options", [{}, {"fontsize": 6, "loc": "upper right"}, {"fontsize": 9}])
def test_the_legend_is_outside_the_data_and_at_least_8_pt(options):
    fig = Figure(figsize=(8, 5))
    axes = fig.subplots(2, 2)
    for ax in axes.flat:
        plot_simulated(ax, T, np.sin(T), "simulated")
        plot_prediction(ax, T, np.sin(T), "predicted (7.22)")
        finish_axes(ax, "x [m]", **options)
    fig.tight_layout()
    renderer = FigureCanvasAgg(fig).get_renderer()
    for ax in axes.flat:
        legend = ax.get_legend()
        assert [t.get_text() for t in legend.get_texts()] == ["simulated", "predicted (7.22)"]
        assert all(t.get_fontsize() >= LEGEND_FONTSIZE for t in legend.get_texts())
        box = legend.get_window_extent(renderer)
        for other in axes.flat:  # neither its own data nor a neighbour's
            assert not overlaps(box, other.get_window_extent(renderer))


def test_a_signal_draws_its_columns_with_their_units():
    ax = Figure().subplots()
    assert STATE.plot(ax=ax, units={"x": "m", "xdot": "m/s"}, name="state") is ax
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == ["x [m]", "xdot [m/s]"]
    np.testing.assert_array_equal(lines[0].get_xdata(), T)
    np.testing.assert_array_equal(lines[1].get_ydata(), np.cos(T))
    assert ax.get_xlabel() == "time t [s]" and ax.get_ylabel() == "state"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["x [m]", "xdot [m/s]"]


def test_one_column_with_one_unit_names_the_axis():
    ax = Figure().subplots()
    STATE.plot("x", ax=ax, units="m")
    assert ax.get_ylabel() == "x [m]" and len(ax.get_lines()) == 1
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), np.sin(T))
    with pytest.raises(KeyError, match="no column 'q'"):
        STATE.plot("q", ax=Figure().subplots())
    with pytest.raises(TypeError, match="units must be"):
        STATE.plot(ax=Figure().subplots(), units=3)


def test_a_result_draws_one_axes_per_signal():
    result = SimulationResult({"state": STATE, "force": FORCE}, final_time=2.0)
    fig = result.plot(["state", "force"], fig=Figure(), units={"state": "m", "force": "N"})
    top, bottom = fig.axes
    assert top.get_ylabel() == "state [m]" and bottom.get_ylabel() == "force [N]"
    np.testing.assert_array_equal(bottom.get_lines()[0].get_ydata(), 3.0 * T)
    assert [line.get_label() for line in top.get_lines()] == ["x [m]", "xdot [m]"]
    with pytest.raises(KeyError, match="no signal 'torque'"):
        result.plot("torque", fig=Figure())
