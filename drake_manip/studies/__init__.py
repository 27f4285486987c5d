# Studies: parameter sweeps and Monte Carlo of the chapter's loops, on one core, all cores or Dask.
"""Studies: sweeps and Monte Carlo of any registered loop, serially, on processes or on Dask.

A :class:`Study` is a scenario (a registered builder of plain values, see
``drake-manip scenarios``), parameter grids or distributions, a duration and a
seed; :meth:`Study.run` returns one row of metrics per run
(:mod:`~drake_manip.studies.metrics`) and writes ``results.parquet`` and
``study.json``.  Workers get recipes (scenario, values, seed), never a Diagram.

Example::

    from drake_manip.studies import Study
    table = Study("computed_torque", {"mass_scale": "uniform(0.8,1.2)"}, samples=20,
                  seed=1).run(executor="dask", workers=2)
"""

from .boundaries import delay_boundary, sampled_boundary, sampled_spectral_radius
from .execution import EXECUTORS, built_loop, clear_cache, run_batch, run_one
from .metrics import METRICS, run_metrics
from .params import Distribution, Grid, Normal, Uniform, parse_values
from .scenarios import Parameter, Scenario, get_scenario, scenario, scenario_names
from .study import Study, load_results

__all__ = ["Distribution", "EXECUTORS", "Grid", "METRICS", "Normal", "Parameter", "Scenario", "Study",
           "Uniform", "built_loop", "clear_cache", "delay_boundary", "get_scenario", "load_results",
           "parse_values", "run_batch", "run_metrics", "run_one", "sampled_boundary",
           "sampled_spectral_radius", "scenario", "scenario_names"]
