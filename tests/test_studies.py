"""Studies: parameter specifications, their errors, the metrics against closed forms, Diagram
reuse, user scenarios, the files a study writes, and the sweep and scenarios commands."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from drake_manip import cli
from drake_manip.loops import build_one_dof_loop
from drake_manip.studies import (Grid, Normal, Parameter, Study, Uniform, built_loop, clear_cache,
                                 get_scenario, parse_values, scenario, scenario_names)


# ---------------------------------------------------------------------------------------------
# Specifications
def test_text_specifications():
    assert parse_values("omega", "2:40:20").values == tuple(np.linspace(2, 40, 20))
    assert parse_values("period", "1e-3..1e-1:15").values == tuple(np.geomspace(1e-3, 1e-1, 15))
    assert parse_values("m", "0.8,1.0,1.2").values == (0.8, 1.0, 1.2)
    assert parse_values("c", "pd,servo").values == ("pd", "servo")
    assert parse_values("b", "true").values == (True,)
    assert parse_values("m", "uniform(0.8,1.2)") == Uniform(0.8, 1.2)
    assert parse_values("n", "normal(0,0.01)") == Normal(0.0, 0.01)
    assert parse_values("m", [1, 2]) == Grid((1, 2))


@pytest.mark.parametrize("params, kwargs, match", [
    ({"omegax": "1"}, {}, "has no parameter 'omegax'"),
    ({"omega": "1:2:0"}, {}, "empty range"),
    ({"omega": "-1,2"}, {}, r"omega \[rad/s\] must lie in"),
    ({"omega": "uniform(2,1)"}, {"samples": 2}, "low < high"),
    ({"omega": "gamma(2,1)"}, {"samples": 2}, "unknown distribution 'gamma'"),
    ({"controller": "uniform(0,1)"}, {"samples": 2}, "cannot be sampled"),
    ({"mass_scale": "normal(1,5)"}, {"samples": 50}, "cannot be sampled within its range"),
    ({"mass_scale": "uniform(0.8,1.2)"}, {}, "give samples"),
    ({"controller": "pid"}, {}, "must be one of"),
    ({}, {"duration": -1.0}, "duration"),
    ({}, {"seed": -2}, "seed"),
])
def test_bad_specifications_are_errors_before_anything_runs(params, kwargs, match):
    with pytest.raises(ValueError, match=match):
        Study("one_dof", params, **kwargs)


def test_unknown_scenario_executor_and_scheduler():
    with pytest.raises(ValueError, match="unknown scenario 'nope'"):
        Study("nope")
    study = Study("one_dof", {"omega": "5"}, duration=0.1)
    with pytest.raises(ValueError, match="executor must be one of"):
        study.run(executor="threads")
    with pytest.raises(ValueError, match="cannot reach the Dask scheduler"):
        study.run(executor="dask", scheduler="tcp://127.0.0.1:9")


def test_runs_are_the_grid_product_times_the_samples_each_seeded_by_its_index():
    a = Study("one_dof", {"omega": "5,10", "controller": "pd,servo", "x0": "normal(0,1)"},
              samples=3, seed=4)
    assert len(a) == 12
    assert [v["omega"] for _, v, _ in a.runs[:6]] == [5.0] * 6
    assert [v["controller"] for _, v, _ in a.runs[:6]] == ["pd"] * 3 + ["servo"] * 3
    b = Study("one_dof", {"omega": "5,10", "controller": "pd,servo", "x0": "normal(0,1)"},
              samples=3, seed=4)
    assert a.runs == b.runs
    c = Study("one_dof", {"omega": "5,10", "controller": "pd,servo", "x0": "normal(0,1)"},
              samples=3, seed=5)
    assert [v["x0"] for _, v, _ in a.runs] != [v["x0"] for _, v, _ in c.runs]
    # Run i's sample comes from SeedSequence(seed, spawn_key=(i, 0)), whatever the study's size.
    for i, values, seed in a.runs:
        rng = np.random.default_rng(np.random.SeedSequence(4, spawn_key=(i, 0)))
        assert values["x0"] == rng.normal(0, 1)
        assert seed == int(np.random.SeedSequence(4, spawn_key=(i, 1)).generate_state(1)[0])


def test_uniform_samples_fill_their_interval():
    study = Study("computed_torque", {"mass_scale": "uniform(0.8,1.2)"}, samples=400, seed=3)
    s = np.array([v["mass_scale"] for _, v, _ in study.runs])
    assert s.min() >= 0.8 and s.max() < 1.2
    # mean 1, standard deviation of the mean 0.4 / sqrt(12 * 400)
    assert abs(s.mean() - 1.0) < 4 * 0.4 / math.sqrt(12 * 400)


# ---------------------------------------------------------------------------------------------
# Metrics against the closed-form step response of the unit-mass servo (7.22)
def step_response(t, omega, zeta):
    wd = omega * math.sqrt(1 - zeta**2)
    return 1 - np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))


def test_metrics_of_an_underdamped_servo_are_those_of_its_closed_form():
    omega, zeta = 10.0, 0.5
    row = Study("one_dof", {"omega": omega, "zeta": zeta}, duration=3.0).run().iloc[0]
    t = np.linspace(0, 3, 3_000_001)
    x = step_response(t, omega, zeta)
    assert row["overshoot"] == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), abs=1e-4)
    rise = t[np.argmax(x >= 0.9)] - t[np.argmax(x >= 0.1)]
    assert row["rise_time"] == pytest.approx(rise, abs=2e-3)
    settle = t[np.flatnonzero(np.abs(x - 1) > 0.02)[-1]]
    assert row["settling_time"] == pytest.approx(settle, abs=2e-3)
    assert row["measured_omega"] == pytest.approx(omega, rel=1e-5)
    assert row["measured_zeta"] == pytest.approx(zeta, rel=1e-5)
    assert (row["design_omega"], row["design_zeta"]) == (omega, zeta)
    assert row["peak_error"] == pytest.approx(1.0)
    assert row["peak_torque"] == pytest.approx(omega**2)  # m k'_p e(0), m = 1
    assert row["steady_state_error"] < 1e-5
    assert row["stable"] and not row["diverged"] and row["saturated_fraction"] == 0.0
    assert row["rms_tracking_error"] == pytest.approx(
        math.sqrt(np.mean((1 - x[::1000]) ** 2)), rel=1e-3)


def test_saturation_and_divergence():
    limited = Study("one_dof", {"omega": 10.0, "effort_limit": 50.0}, duration=1.0).run().iloc[0]
    # The command m k'_p e(0) = 100 N exceeds 50 N at the start, so some samples sat at the limit.
    assert 0.0 < limited["saturated_fraction"] < 1.0 and limited["peak_torque"] >= 50.0
    from drake_manip.studies import sampled_boundary

    T = 0.02
    c = sampled_boundary(1.0)
    table = Study("limit_sampling", {"omega": f"{0.8 * c / T!r},{1.5 * c / T!r}", "period": T},
                  duration=3.0).run()
    inside, outside = table.iloc[0], table.iloc[1]
    assert inside["stable"] and not inside["diverged"]
    assert outside["diverged"] and not outside["stable"] and 0 < outside["diverged_time"] < 3.0


# ---------------------------------------------------------------------------------------------
# Diagram reuse and user scenarios
def test_a_worker_reuses_its_diagram_and_sets_the_context_values():
    clear_cache()
    sc = get_scenario("one_dof")
    values = sc.defaults
    loop, reused = built_loop(sc, sc.structural(values))
    again, reused_again = built_loop(sc, sc.structural(dict(values, x0=0.5)))
    assert not reused and reused_again and again is loop
    _, other = built_loop(sc, sc.structural(dict(values, omega=3.0)))
    assert not other
    study = Study("one_dof", {"x0": "-1,0,0.5"}, duration=1.0)
    with_reuse, without = study.run(), study.run(reuse=False)
    pd.testing.assert_frame_equal(with_reuse.drop(columns="wall_time"),
                                  without.drop(columns="wall_time"), check_exact=True)
    # Critically damped: no overshoot, the largest error is the initial one, |x_d - x0|.
    np.testing.assert_allclose(with_reuse["peak_error"], [2.0, 1.0, 0.5], rtol=1e-12)


@scenario("test_pd_mass", duration=3.0,
          parameters=[Parameter("kp", "N/m", 16.0, low=0.0), Parameter("kv", "N s/m", 4.0, low=0.0),
                      Parameter("mass", "kg", 4.0, low=1e-3)])
def _pd_mass(kp, kv, mass):
    """A physical PD on a mass (7.20)."""
    return build_one_dof_loop(controller="pd", kp=kp, kv=kv, desired=1.0, primitives=True,
                              plant_params=dict(mass=mass))


def test_a_user_scenario_registers_with_the_decorator():
    assert "test_pd_mass" in scenario_names()
    table = Study("test_pd_mass", {"kp": "16,64"}).run()
    m, kv = 4.0, 4.0
    for kp, row in zip((16.0, 64.0), table.itertuples()):
        assert row.measured_omega == pytest.approx(math.sqrt(kp / m), rel=1e-5)  # (7.23)
        assert row.measured_zeta == pytest.approx(kv / (2 * math.sqrt(kp * m)), rel=1e-5)  # (7.24)
    with pytest.raises(ValueError, match="registered already"):
        scenario("test_pd_mass", parameters=[])(lambda: None)


# ---------------------------------------------------------------------------------------------
# Files and commands
def test_sweep_writes_the_results_the_spec_and_the_plots(tmp_path, capsys):
    code = cli.main(["sweep", "limit_sampling", "--param", "omega=10..60:3", "--param",
                     "period=0.01,0.02", "--duration", "0.5", "--out", str(tmp_path)])
    assert code == 0
    table = pd.read_parquet(tmp_path / "results.parquet")
    again = Study("limit_sampling", {"omega": "10..60:3", "period": "0.01,0.02"},
                  duration=0.5).run()
    pd.testing.assert_frame_equal(table.drop(columns="wall_time"), again.drop(columns="wall_time"),
                                  check_exact=True)
    info = json.loads((tmp_path / "study.json").read_text())
    assert info["spec"]["params"] == {"omega": "10..60:3", "period": "0.01,0.02"}
    assert set(info["versions"]) == {"python", "drake", "drake_manip"} and info["completed"]
    assert (tmp_path / "stability_map.png").stat().st_size > 0
    assert "6 runs" in capsys.readouterr().out


def test_sweep_errors_are_one_line(tmp_path, capsys):
    assert cli.main(["sweep", "one_dof", "--param", "omega", "--out", str(tmp_path)]) == 2
    assert cli.main(["sweep", "one_dof", "--param", "zeta=1:2:0", "--out", str(tmp_path)]) == 2
    assert cli.main(["sweep", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("drake-manip sweep: error:") for line in err)
    assert "NAME=VALUES" in err[0] and "empty range" in err[1] and "unknown scenario" in err[2]


def test_scenarios_lists_every_parameter_with_unit_and_range(capsys):
    assert cli.main(["scenarios"]) == 0
    out = capsys.readouterr().out
    for name in scenario_names():
        assert f"{name}:" in out
        for p in get_scenario(name).parameters:
            assert p.name in out
    assert "[rad/s]" in out and "period" in out and "[0.001, 10000]" in out


def test_demo_sampling_map_meets_the_exact_boundary_and_shows_on_the_studies_page(tmp_path):
    from drake_manip.output.gallery import write_studies_page
    from drake_manip.studies.demo import run_demo_studies

    (path,) = run_demo_studies(tmp_path, executor="processes", workers=2, names=["sampling_map"])
    summary = json.loads(path.read_text())
    assert summary["runs"] == 13 * 6 and len(summary["comparisons"]) == 6
    assert all(c["agrees"] for c in summary["comparisons"])
    page = write_studies_page(tmp_path).read_text()
    assert 'id="sampling_map"' in page and "studies/sampling_map/stability_map.png" in page
    assert "6 of 6 comparisons" in page
