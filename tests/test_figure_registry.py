# Tests of the figure registry, Comparison and run_figure, with test-only figures (no chapter figure).
"""Tests of :mod:`drake_manip.figures` and :mod:`drake_manip.figures.runner`.

Every test works on a registry of its own (the module's ``_REGISTRY`` and
module discovery are patched), so the chapter figures other modules register
play no part.
"""

import json
import sys

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip import figures
from drake_manip.figures import Comparison, Figure, FigureRun, all_figures, get_figure, register
from drake_manip.figures.runner import run_figure
from drake_manip.loops.simulation import LoopBuilder, SimulationResult
from plants import add_prismatic_mass


def _no_run(duration=None, **options):
    raise AssertionError("not to be run")


def _figure(name, number="7.9", **kwargs):
    return Figure(name=name, number=number, title=f"test figure {name}", section="7.3",
                  equations=("7.20",), run=kwargs.pop("run", _no_run), **kwargs)


@pytest.fixture
def registry(monkeypatch):
    """An empty registry, without discovery of the package's figure modules."""
    fresh = {}
    monkeypatch.setattr(figures, "_REGISTRY", fresh)
    monkeypatch.setattr(figures, "_load_all", lambda: None)
    return fresh


# ----------------------------------------------------------------------------- registry

def test_register_and_get(registry):
    fig = _figure("test_only_a")
    assert register(fig) is fig
    assert get_figure("test_only_a") is fig
    assert register(fig) is fig  # registering the same figure again is harmless
    assert list(registry) == ["test_only_a"]


def test_duplicate_name_is_refused(registry):
    register(_figure("test_only_dup"))
    with pytest.raises(ValueError, match="a figure named 'test_only_dup' is registered already"):
        register(_figure("test_only_dup", number="7.10"))


def test_unknown_figure_lists_the_figures(registry):
    register(_figure("test_only_b", number="7.12"))
    register(_figure("test_only_a", number="7.2"))
    with pytest.raises(ValueError, match=r"unknown figure 'nope'; the figures are: test_only_a, test_only_b"):
        get_figure("nope")


def test_all_figures_in_chapter_order(registry):
    numbers = {"test_only_p": "7.10", "test_only_q": "7.9", "test_only_r": "7.9-7.10",
               "test_only_s": "7.2", "test_only_t": "7.5-7.8", "test_only_u": "7.9"}
    for name, number in numbers.items():
        register(_figure(name, number=number))
    order = [f.name for f in all_figures()]
    # 7.2 < 7.5-7.8 < 7.9 (by name) < 7.9-7.10 < 7.10: numerically, not as text.
    assert order == ["test_only_s", "test_only_t", "test_only_q", "test_only_u", "test_only_r", "test_only_p"]


def test_discovery_imports_figure_modules(monkeypatch, tmp_path):
    """Every public module of the package is imported; runner and _private ones are not."""
    monkeypatch.setattr(figures, "_REGISTRY", {})
    (tmp_path / "test_only_discovered.py").write_text(
        "from drake_manip.figures import Figure, register\n"
        "register(Figure('test_only_found', '7.14', 't', '7.4', (), run=lambda duration=None: None))\n")
    (tmp_path / "_test_only_private.py").write_text("raise ImportError('private modules are not figures')\n")
    (tmp_path / "runner.py").write_text("raise ImportError('the runner is not a figure')\n")
    monkeypatch.setattr(figures, "__path__", [str(tmp_path)])
    try:
        assert [f.name for f in all_figures()] == ["test_only_found"]
        assert get_figure("test_only_found").number == "7.14"
    finally:
        sys.modules.pop("drake_manip.figures.test_only_discovered", None)


@pytest.mark.parametrize("kwargs, message", [
    (dict(name="Fig 7.9"), "name must be lower-case letters, digits and '_'"),
    (dict(name="test_only", options=("omega", "speed")), r"options must be among .* got \['speed'\]"),
])
def test_bad_figure(kwargs, message):
    with pytest.raises(ValueError, match=message):
        _figure(**kwargs)


# ----------------------------------------------------------------------------- comparisons

@pytest.mark.parametrize("relation, predicted, measured, tolerance, agrees", [
    ("=", 2.0, 2.0, 0.0, True),
    ("=", 2.0, 2.05, 0.1, True),
    ("=", 2.0, 1.95, 0.1, True),
    ("=", 2.0, 2.2, 0.1, False),
    ("=", 2.0, float("nan"), 0.1, False),
    ("<", 2.0, 1.9, 1e-6, True),
    ("<", 2.0, 2.0, 1e-6, False),
    ("<", 2.0, 2.1, 1e-6, False),
    (">", 2.0, 2.1, 1e-6, True),
    (">", 2.0, 2.0, 1e-6, False),
    (">", 2.0, 1.9, 1e-6, False),
])
def test_comparison_agrees(relation, predicted, measured, tolerance, agrees):
    c = Comparison("x [m]", predicted, measured, tolerance=tolerance, relation=relation)
    assert c.agrees is agrees
    c_np = Comparison("x [m]", np.float64(predicted), np.float64(measured), tolerance=tolerance,
                      relation=relation)
    assert c_np.agrees is agrees  # a Python bool, even for numpy scalars (JSON can write it)


def test_comparison_as_dict_and_bad_relation():
    c = Comparison("omega_d [rad/s]", 1.6, 1.6001, tolerance=1e-3, equation="7.14")
    assert c.as_dict() == dict(quantity="omega_d [rad/s]", predicted=1.6, measured=1.6001, tolerance=1e-3,
                               relation="=", equation="7.14", agrees=True)
    with pytest.raises(ValueError, match="relation must be '=', '<' or '>', got '<='"):
        Comparison("x", 1.0, 1.0, relation="<=")


# ----------------------------------------------------------------------------- run_figure

def _tiny_run(duration=None, omega=None):
    """A free mass launched at speed omega (default 2) for ``duration`` (default 0.5): x = omega t."""
    duration = 0.5 if duration is None else duration
    omega = 2.0 if omega is None else omega
    lb = LoopBuilder("tiny figure")
    plant = lb.add("plant", MultibodyPlant(0.0))
    add_prismatic_mass(plant, 1.0)
    zero = lb.add("no force", ConstantVectorSource([0.0]))
    lb.connect(zero.get_output_port(), plant.get_actuation_input_port())
    lb.log("y", plant.get_state_output_port(), ["y", "ydot"])
    loop = lb.build(plant)
    result = loop.simulate(duration, velocities=[omega])

    def plot(fig):
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(result["y"].time, result["y"]["y"], label="simulated")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("y [m]")
        ax.legend()

    final = result["y"].final[0]
    return FigureRun(diagram=loop.diagram, results={"main": result},
                     comparisons=[Comparison("y(T) [m]", np.float64(omega * duration), final,
                                             tolerance=1e-9, equation="7.0")],
                     plot=plot, notes=dict(omega=omega, samples=np.arange(3), gain=np.float32(0.5)))


def test_run_figure_rejects_options_it_does_not_take(registry):
    fig = _figure("test_only_tiny", run=_tiny_run, options=("omega",))
    with pytest.raises(ValueError, match=r"figure test_only_tiny does not take zeta \(it takes omega\)"):
        run_figure(fig, zeta=0.5)
    plain = _figure("test_only_plain", run=_tiny_run)
    with pytest.raises(ValueError, match=r"does not take omega, period \(it takes no options\)"):
        run_figure(plain, omega=1.0, period=0.1)


def test_run_figure_passes_options_and_ignores_none(registry):
    fig = _figure("test_only_tiny", run=_tiny_run, options=("omega",))
    out = run_figure(fig, duration=0.25, omega=4.0, zeta=None)
    assert out.files == {}
    assert out.figure is fig and out.seconds >= 0
    assert out.run.results["main"]["y"].final[0] == pytest.approx(1.0, rel=1e-12)
    assert all(c.agrees for c in out.run.comparisons)


def test_run_figure_writes_its_files(registry, tmp_path):
    fig = _figure("test_only_tiny", number="7.9", run=_tiny_run, options=("omega",))
    out = run_figure(fig, tmp_path, omega=3.0)
    folder = tmp_path / "test_only_tiny"
    assert out.files == {"dot": folder / "diagram.dot", "svg": folder / "diagram.svg",
                         "plot": folder / "response.png", "log:main": folder / "main.npz",
                         "analysis": folder / "analysis.json", "bode": folder / "bode.png",
                         "poles": folder / "poles.png", "summary": folder / "summary.json"}
    # The loop analysis of the free mass x'' = f: a double pole at the origin, no design.
    analysis = json.loads(out.files["analysis"].read_text())
    np.testing.assert_allclose(analysis["poles"], [[0.0, 0.0], [0.0, 0.0]], atol=1e-12)
    assert analysis["design"] is None
    assert "tiny figure</FONT>" in out.files["dot"].read_text()  # the control picture's title
    assert b"<svg" in out.files["svg"].read_bytes()
    assert out.files["plot"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    loaded = SimulationResult.load_npz(out.files["log:main"])
    np.testing.assert_allclose(loaded["y"]["y"], 3.0 * loaded["y"].time, atol=1e-12)
    summary = json.loads(out.files["summary"].read_text())
    assert summary["name"] == "test_only_tiny" and summary["number"] == "7.9"
    assert summary["equations"] == ["7.20"]
    (comparison,) = summary["comparisons"]
    assert comparison["agrees"] is True
    assert comparison["predicted"] == pytest.approx(1.5) and comparison["measured"] == pytest.approx(1.5)
    assert summary["notes"] == {"omega": 3.0, "samples": [0, 1, 2], "gain": 0.5}
    assert summary["files"]["svg"] == "diagram.svg"


def test_comparison_rejects_negative_tolerance():
    with pytest.raises(ValueError, match="tolerance must be non-negative"):
        Comparison("x", 1.0, 1.0, tolerance=-1e-3)


def test_section_orders_before_figure_number(registry):
    """Section 7.2's Fig 7.5-7.8 comes before section 7.4.1's limits, which come before 7.5's Fig 7.15."""
    register(Figure("test_only_limit", "7.4.1", "t", "7.4.1", (), run=_no_run))
    register(Figure("test_only_passive", "7.5-7.8", "t", "7.2", (), run=_no_run))
    register(Figure("test_only_gear", "7.15", "t", "7.5", (), run=_no_run))
    assert [f.name for f in all_figures()] == ["test_only_passive", "test_only_limit", "test_only_gear"]
