# Tests of the benchmark harness: a tiny run's report structure, and the benchmark tasks' physics.
"""The benchmark harness on a tiny configuration (a few steps of every section that runs with
the dev extra), so that it cannot rot; and the benchmark's controller variants and trajectory
against independent answers (Drake's C++ InverseDynamicsController, numpy). No timing is
asserted. The bdsim comparison needs the bench extra; its physics cross-check runs inside the
benchmark itself, which refuses to report a ratio when bdsim and Drake disagree."""

import gc
import json

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig

from benchmarks import accuracy, report, run, sections, timing
from benchmarks.levers import LEVERS, LeverComputedTorque, lever_factory
from benchmarks.tasks import (TrackingTask, build_loop, desired_from_drake, drake_inverse_dynamics,
                              make_arm_plant, two_link_arm)
from benchmarks.variants import (cpp_computed_torque, nested_parts_computed_torque,
                                 python_servo_cpp_inverse_dynamics)

DEV_SECTIONS = ("controllers", "operational_space", "scaling", "levers", "profile")


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    # The harness collects garbage before every timed repetition; the test session's own
    # long-lived objects (every collected test, the imported packages) are frozen out of those
    # collections, which then scan what the benchmark itself allocated.
    gc.freeze()
    try:
        results = run.run(run.CONFIGS["quick"], only=DEV_SECTIONS, out_dir=out, log=lambda *a: None)
    finally:
        gc.unfreeze()
    return results, out


@pytest.fixture(scope="module")
def task():
    return TrackingTask.for_arm(two_link_arm())


def _check_summary(s):
    assert set(s) == {"median", "q1", "q3", "min", "max", "spread"}
    assert s["min"] <= s["q1"] <= s["median"] <= s["q3"] <= s["max"]


# --- the tiny run -----------------------------------------------------------------------------

def test_tiny_run_reports_every_section_and_writes_its_files(tiny_run):
    results, out = tiny_run
    assert set(results["sections"]) == set(DEV_SECTIONS)
    assert {"cpu_model", "cores", "load_before", "load_after", "run_seconds"} <= set(results["machine"])
    assert {"Python", "drake", "numpy", "bdsim", "roboticstoolbox-python"} <= set(results["versions"])
    assert set(results["source"]) == {"commit", "modified"}
    text = (out / "RESULTS.md").read_text()
    for heading in ("## Machine", "## Targets (issue 6)", "## 1-2.", "## 5. Scaling", "## Speed levers"):
        assert heading in text
    assert results["machine"]["cpu_model"] in text
    assert json.loads((out / "results.json").read_text())["targets"] == results["targets"]
    assert (out / "scaling.png").stat().st_size > 0


def test_report_renders_again_from_its_json(tiny_run, capsys):
    _, out = tiny_run
    before = (out / "RESULTS.md").read_text()
    assert run.main(["--render-only", "--out", str(out)]) == 0
    assert (out / "RESULTS.md").read_text() == before
    assert "wrote" in capsys.readouterr().out


def test_controller_cases_hold_summaries_ratios_and_agree_with_drake(tiny_run):
    results, _ = tiny_run
    cases = results["sections"]["controllers"]["cases"]
    two_link = [c for c in cases if c["dofs"] == 2]
    assert {c["plant"] for c in two_link} == {"discrete 1 kHz", "continuous"}
    for case in cases:
        v = case["variants"]
        assert sections.OPEN in v and sections.DRAKE in v
        assert (sections.REST in v) == (case["plant"] == "discrete 1 kHz")
        for name, entry in v.items():
            if "unavailable" in entry:
                continue
            _check_summary(entry["wall"])
            _check_summary(entry["cpu"])
            assert entry["repetitions"] == run.CONFIGS["quick"].repetitions
            if name in (sections.OPEN, sections.REST):
                continue
            # Same law, same plant: the closed loops end where Drake's controller ends.
            if name != sections.OURS_CT_SAMPLED:
                assert entry["same_result"], (case["arm"], case["plant"], name)
            _check_summary(entry["ratio_to_drake"]["wall"])
            _check_summary(entry["overhead_over_open_loop"]["wall"])
        assert v[sections.DRAKE]["ratio_to_drake"]["wall"]["median"] == pytest.approx(1.0)


def test_targets_list_every_issue_target_with_a_verdict(tiny_run):
    results, _ = tiny_run
    targets = results["targets"]
    assert [t["target"] for t in targets] == [t[0] for t in report.TARGETS]
    for t in targets:
        assert (t["value"] is None) == (t["met"] is None)
        if t["value"] is None:
            assert t["note"]
    bdsim_target = targets[-1]
    assert bdsim_target["met"] is None and bdsim_target["note"] == "not measured in this run"


def test_operational_space_run_tracks_and_reports_a_real_time_factor(tiny_run):
    results, _ = tiny_run
    osc = results["sections"]["operational_space"]
    assert osc["arm"] == "iiwa14" and osc["tracks"]
    assert osc["final_task_error"] < 1e-3
    for name, v in osc["variants"].items():
        _check_summary(v["real_time_factor"])
        _check_summary(v["ratio_to_headline"]["wall"])
    target = next(t for t in results["targets"] if t["target"].startswith("operational space"))
    assert target["value"] == osc["real_time_factor"]["median"]


def test_scaling_and_levers_report_costs_per_step(tiny_run):
    results, _ = tiny_run
    scaling = results["sections"]["scaling"]
    assert "2" in scaling["points"][sections.DRAKE]
    for name, fit in scaling["fits"].items():
        assert len(fit["dofs"]) >= 2 and np.isfinite(fit["exponent"])
    levers = results["sections"]["levers"]["cases"][0]
    assert levers["dofs"] == 2
    for name in LEVERS:
        entry = levers["variants"][name]
        assert set(entry["cost_per_step_us"]["wall"]) == {"median", "q1", "q3", "min", "max"}
        assert entry["final_difference_from_drake"] < 1e-6


# --- the task and the controller variants against independent answers -------------------------

def test_drake_trajectory_source_matches_the_closed_form(task):
    times = np.linspace(0.0, 3.0, 7)
    for drake_value, ours in zip(desired_from_drake(task, times), task.desired(times)):
        np.testing.assert_allclose(drake_value, ours, atol=1e-12)
    t = np.linspace(0.0, 1.0, 2001)
    q, v, a = task.desired(t)
    np.testing.assert_allclose(np.gradient(q, t, axis=0)[1:-1], v[1:-1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(v, t, axis=0)[1:-1], a[1:-1], atol=1e-4)


def test_reference_solution_obeys_the_error_dynamics(task):
    t = np.linspace(0.0, 2.0, 4001)
    e = task.reference_positions(t) - task.desired(t)[0]
    de = np.gradient(e, t, axis=0)
    dde = np.gradient(de, t, axis=0)
    residual = dde + task.kv * de + task.kp * e
    assert np.abs(residual[2:-2]).max() < 1e-3 * np.abs(task.kp * e).max()
    e0, de0 = task.initial_error()
    np.testing.assert_allclose(e[0], e0, atol=1e-15)
    np.testing.assert_allclose(e0, -task.amplitude * np.sin(task.phase))
    np.testing.assert_allclose(de0, -task.amplitude * task.frequency * np.cos(task.phase))


def _torque(system, plant_context_values, task):
    x, xd, ad = plant_context_values
    context = system.CreateDefaultContext()
    system.GetInputPort("estimated_state").FixValue(context, x)
    system.GetInputPort("desired_state").FixValue(context, xd)
    system.GetInputPort("desired_acceleration").FixValue(context, ad)
    return system.GetOutputPort("generalized_force").Eval(context)


@pytest.mark.parametrize("variant", list(LEVERS) + ["cpp", "python servo", "nested parts"])
def test_benchmark_controllers_compute_drakes_torque(task, variant):
    plant = make_arm_plant(task.arm)
    drake = drake_inverse_dynamics(plant, task)
    if variant == "cpp":
        system = cpp_computed_torque(plant, task)
    elif variant == "python servo":
        system = python_servo_cpp_inverse_dynamics(plant, task)
    elif variant == "nested parts":
        system = nested_parts_computed_torque(plant, task)
    else:
        system = lever_factory(**LEVERS[variant])(plant, task)
    rng = np.random.default_rng(3)
    for _ in range(4):
        values = (rng.uniform(-2, 2, 4), rng.uniform(-2, 2, 4), rng.uniform(-5, 5, 2))
        # With zero integral state (k_i = 0 here) every variant is Drake's law.
        np.testing.assert_allclose(_torque(system, values, task), _torque(drake, values, task),
                                   rtol=1e-12, atol=1e-10)


def test_open_loop_floor_falls_under_gravity(task):
    loop = build_loop(task, None, time_step=1e-3, name="open")
    _, _, simulator = loop.run(0.1)
    q = loop.positions(simulator)
    # Released horizontal at rest, the arm starts falling: q1 decreases (positive q raises it).
    assert q[0] < -0.01


# --- timing and accuracy helpers --------------------------------------------------------------

def test_summarize_gives_quartiles():
    s = timing.summarize([5.0, 1.0, 3.0, 2.0, 4.0])
    assert (s["median"], s["q1"], s["q3"], s["min"], s["max"]) == (3.0, 2.0, 4.0, 1.0, 5.0)
    assert s["spread"] == pytest.approx(2.0 / 3.0)


def test_interleaved_runs_every_variant_once_per_repetition():
    log = []
    runs = {name: (lambda name=name: (log.append(name), (1.0, 0.5))[1]) for name in "abc"}
    samples = timing.interleaved(runs, repetitions=4, warmup=1, seed=7)
    assert log[:3] == ["a", "b", "c"]
    blocks = [log[3 + 3 * i: 6 + 3 * i] for i in range(4)]
    assert all(sorted(b) == ["a", "b", "c"] for b in blocks)
    assert len({tuple(b) for b in blocks}) > 1
    assert samples["a"].wall == [1.0] * 4 and samples["b"].cpu == [0.5] * 4


def test_paired_ratios_are_per_repetition():
    a, b = timing.Samples("a", [2.0, 6.0, 3.0], [1, 1, 1]), timing.Samples("b", [1.0, 3.0, 1.0], [1, 1, 1])
    assert timing.paired(a, b)["wall"]["median"] == 2.0
    assert timing.paired(a, b, how="overhead")["wall"]["max"] == 2.0
    assert timing.paired(a, b, how="difference")["wall"]["median"] == 2.0


def test_loosest_passing_tolerance():
    found = accuracy.loosest_passing(lambda tol: 10 * tol, limit=1e-5, ladder=(1e-3, 1e-5, 1e-6, 1e-7))
    assert found["tolerance"] == 1e-6 and found["error"] == pytest.approx(1e-5)
    assert [t for t, _ in found["tried"]] == [1e-3, 1e-5, 1e-6]
    assert accuracy.loosest_passing(lambda tol: 1.0, limit=1e-5, ladder=(1e-3,))["tolerance"] is None


def test_fixed_step_config_takes_exactly_the_steps_per_sample_interval(task):
    """Drake's RK5 without error control: k equal steps per interval, no rounding-error step."""
    loop = build_loop(task, drake_inverse_dynamics, time_step=0.0, name="drake")
    times = accuracy.sample_times(0.5, 6)
    for k in (3, 4):
        config = SimulatorConfig(**accuracy.fixed_step_config("runge_kutta5", 0.1, k))
        loop.sampled_run(times, config)
        assert loop.last_stats["steps"] == 5 * k
    found = accuracy.drake_fixed_step_settings(loop, times, limit=1e-4, steps=(1, 4, 8))
    entry = found["runge_kutta5 fixed step"]
    assert entry["tolerance"] in (1, 4, 8) and entry["step"] == pytest.approx(0.1 / entry["tolerance"])
    assert entry["error"] <= 1e-4


# --- bad arguments ----------------------------------------------------------------------------

def test_bad_arguments_name_what_was_expected(task):
    with pytest.raises(ValueError, match="repetitions must be >= 1"):
        timing.interleaved({"a": lambda: (1.0, 1.0)}, repetitions=0)
    with pytest.raises(ValueError, match="how must be 'ratio', 'overhead' or 'difference'"):
        timing.paired(timing.Samples("a", [1.0], [1.0]), timing.Samples("b", [1.0], [1.0]), how="x")
    with pytest.raises(ValueError, match=r"unknown sections \['nope'\]"):
        run.run(run.CONFIGS["quick"], only=("nope",), write=False)
    with pytest.raises(ValueError, match="integral must be None, 'continuous' or 'discrete'"):
        LeverComputedTorque(make_arm_plant(task.arm), task.kp, task.kv, integral="both")
    with pytest.raises(ValueError, match="reference_positions needs zeta = 1"):
        TrackingTask.for_arm(two_link_arm(), zeta=0.7).reference_positions([0.0])
