# The static catalogue of the figures is the registry; write_figure leaves whole folders or none.
"""The figures' catalogue read from source (what ``list`` and ``--help`` show without importing
Drake) against the registered figures; the durations and ranges a Figure declares; and the
all-or-nothing folder of :func:`~drake_manip.figures.runner.write_figure`."""

import json

import pytest

from drake_manip import figures
from drake_manip.figures import Figure, FigureEntry, FigureRun, OPTIONS
from drake_manip.figures._catalogue import read_entries
from drake_manip.figures.runner import write_figure


def test_the_catalogue_read_from_source_is_the_registry():
    registered = [figures.entry_of(f) for f in figures.all_figures()]
    assert figures.catalogue() == registered
    assert len(registered) >= 17


def test_every_figure_declares_a_meaningful_duration_range_and_option_ranges():
    for entry in figures.catalogue():
        assert 0 < entry.min_duration <= entry.default_duration <= entry.max_duration, entry.name
        for option in entry.options:
            low, high = entry.option_range(option)
            assert OPTIONS[option].low <= low <= high <= OPTIONS[option].high, (entry.name, option)


def test_the_source_reader_evaluates_constants_tuples_and_arithmetic(tmp_path):
    source = tmp_path / "toy.py"
    source.write_text(
        'A, B = 0.5, 2.0\nT = A * 4\nFIG = register(Figure(\n    name="toy_1", number="7.9", '
        'title="t", section="7.3", equations=("7.1",),\n    run=run, options=("omega",), '
        'default_duration=2 * T + B, min_duration=T, ranges=(("omega", 1, 2 ** 3),)))\n')
    (entry,) = read_entries(source, "toy")
    assert entry == FigureEntry("toy_1", "7.9", "t", "7.3", ("7.1",), ("omega",), 6.0, 2.0,
                                figures.MAX_DURATION, (("omega", 1, 8),), "toy")
    source.write_text('FIG = register(Figure(name="toy_2", number="7.9", title=make_title(), '
                      'section="7.3", equations=(), run=run))\n')
    assert read_entries(source, "toy") is None  # not literal: the module is imported instead


def _figure(**fields):
    return Figure(**{**dict(name="test_only_x", number="7.9", title="x", section="7.3",
                            equations=(), run=lambda duration=None: None), **fields})


def test_a_figure_refuses_durations_and_options_outside_its_ranges():
    fig = _figure(options=("omega", "mass_scale"), default_duration=3.0, min_duration=1.5,
                  max_duration=10.0, ranges=(("omega", 1.0, 20.0),))
    assert fig.check_duration(None) == 3.0 and fig.check_duration(10.0) == 10.0
    with pytest.raises(ValueError, match=r"duration 1e-300 s is too short .*at least 1.5 s"):
        fig.check_duration(1e-300)
    with pytest.raises(ValueError, match=r"duration 1e\+09 s is beyond its maximum 10 s"):
        fig.check_duration(1e9)
    with pytest.raises(ValueError, match="duration must be a number"):
        fig.check_duration(float("nan"))
    assert fig.given_options(dict(omega=20.0, mass_scale=None)) == dict(omega=20.0)
    with pytest.raises(ValueError, match=r"test_only_x takes omega in \[1, 20\] rad/s, got 25"):
        fig.given_options(dict(omega=25.0))
    with pytest.raises(ValueError, match=r"mass_scale in \[0.1, 10\], got 11"):
        fig.given_options(dict(mass_scale=11.0))
    with pytest.raises(ValueError, match="does not take ki"):
        fig.given_options(dict(ki=1.0))
    with pytest.raises(ValueError, match="min_duration <= default_duration"):
        _figure(default_duration=1.0, min_duration=2.0)
    with pytest.raises(ValueError, match="ranges must be"):
        _figure(options=("omega",), ranges=(("zeta", 0.0, 1.0),))


@pytest.fixture(scope="module")
def tiny_run():
    from figure_fixtures import pd_goal_figure

    figure = pd_goal_figure()
    return figure, figure.run(0.2)


def test_write_figure_replaces_the_folder_whole_and_removes_stale_files(tiny_run, tmp_path):
    figure, run = tiny_run
    folder = tmp_path / figure.name
    folder.mkdir()
    (folder / "stale.npz").write_text("from an earlier run")
    files = write_figure(figure, run, folder, analysis=False)
    assert sorted(p.name for p in folder.iterdir()) == sorted(p.name for p in files.values())
    assert "stale.npz" not in {p.name for p in folder.iterdir()}
    assert json.loads(files["summary"].read_text())["name"] == figure.name
    assert sorted(p.name for p in tmp_path.iterdir()) == [figure.name]  # no temporary folder


@pytest.mark.parametrize("breaks", ["plot", "log"])
def test_an_interrupted_write_leaves_the_earlier_folder_as_it_was(tiny_run, tmp_path, breaks,
                                                                  monkeypatch):
    figure, run = tiny_run
    folder = tmp_path / figure.name
    folder.mkdir()
    (folder / "summary.json").write_text("earlier")

    def fail(*args, **kwargs):
        raise KeyboardInterrupt

    if breaks == "plot":
        run = FigureRun(run.diagram, run.results, run.comparisons, fail, run.notes)
    else:
        from drake_manip.loops.simulation import SimulationResult

        monkeypatch.setattr(SimulationResult, "save_npz", fail)
    with pytest.raises(KeyboardInterrupt):
        write_figure(figure, run, folder)
    assert [p.name for p in folder.iterdir()] == ["summary.json"]
    assert (folder / "summary.json").read_text() == "earlier"
    assert sorted(p.name for p in tmp_path.iterdir()) == [figure.name]


def test_an_interrupted_first_write_creates_no_folder(tiny_run, tmp_path):
    figure, run = tiny_run

    def fail(fig):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_figure(figure, FigureRun(run.diagram, run.results, run.comparisons, fail), tmp_path / "x")
    assert list(tmp_path.iterdir()) == []
