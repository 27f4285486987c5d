# Running a study's runs: one run from its recipe, batches of runs, and the three executors.
"""Running runs from their recipes, serially, on local processes or on Dask.

A run's recipe is its scenario, its values and its seed; a worker builds the
Diagram from the structural values (or reuses the one it built last for the
same values, :func:`built_loop`), sets the context values in a fresh Context,
simulates and returns the metrics (:mod:`~drake_manip.studies.metrics`).  No
Diagram, Context or simulator crosses a process boundary.

The executors yield ``(batch index, rows)`` as batches complete:

- ``"serial"``: in this process;
- ``"processes"``: ``concurrent.futures.ProcessPoolExecutor``;
- ``"dask"``: ``distributed`` futures (``retries`` re-run a task whose worker
  died), on an embedded ``LocalCluster`` or on the cluster whose scheduler is
  at ``scheduler``.
"""

from __future__ import annotations

import logging
import math
import multiprocessing
import time
import warnings
from collections import OrderedDict
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np

from ..loops import ActuatorSaturationWarning, SimulationDiverged
from .metrics import METRICS, run_metrics

__all__ = ["EXECUTORS", "built_loop", "clear_cache", "connect_scheduler", "execute", "run_batch", "run_one"]

EXECUTORS = ("serial", "processes", "dask")
"""The executor names :func:`execute` takes."""

_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 8
_RETRIES = 3


def _cache_key(scenario, structural) -> tuple:
    return (scenario.name,) + tuple((k, repr(v)) for k, v in sorted(structural.items()))


def built_loop(scenario, structural: dict):
    """The ControlLoop of ``scenario`` for these structural values, built once per process.

    Returns:
        ``(loop, reused)``: the loop and whether it came from this process's cache.
    """
    key = _cache_key(scenario, structural)
    loop = _CACHE.get(key)
    if loop is not None:
        _CACHE.move_to_end(key)
        return loop, True
    loop = scenario.builder(**structural)
    _CACHE[key] = loop
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return loop, False


def clear_cache():
    """Forgets this process's built Diagrams."""
    _CACHE.clear()


def run_one(scenario, values: dict, seed: int, duration: float, *, reuse: bool = True) -> dict:
    """Simulates one run and returns its metrics, ``wall_time`` [s] and ``error`` ("" if none).

    Args:
        scenario: The :class:`~drake_manip.studies.scenarios.Scenario`.
        values: Every parameter's value.
        seed: The run's seed (the ``rng`` its ``prepare`` gets).
        duration: Simulated time [s].
        reuse: Reuse a Diagram built for the same structural values.
    """
    start = time.perf_counter()
    row = {m: math.nan for m in METRICS}
    row.update(diverged=False, stable=False, error="")
    try:
        structural = scenario.structural(values)
        if reuse:
            loop, _ = built_loop(scenario, structural)
        else:
            loop = scenario.builder(**structural)
        context = loop.create_context()
        if scenario.prepare is not None:
            scenario.prepare(loop, context, values, np.random.default_rng(seed))
        try:
            with warnings.catch_warnings():
                # The table's saturated_fraction records it per run; one warning per run would bury the study's output.
                warnings.simplefilter("ignore", ActuatorSaturationWarning)
                result, stopped = loop.simulate(duration, context=context, **scenario.simulate), None
        except SimulationDiverged as err:
            result, stopped = err.result, err.time
        row.update(run_metrics(loop, result, diverged_time=stopped))
        if scenario.design is not None:
            row["design_omega"], row["design_zeta"] = (float(v) for v in scenario.design(values))
        if scenario.metrics is not None:
            row.update(scenario.metrics(loop, result, values))
    except (ValueError, RuntimeError) as err:
        row["error"] = " ".join(f"{type(err).__name__}: {err}".split())
    row["wall_time"] = time.perf_counter() - start
    return row


def run_batch(scenario, runs, duration: float, reuse: bool = True) -> list[dict]:
    """One row of metrics per run, with ``run`` = its index.

    Args:
        scenario: The scenario's name.
        runs: The recipes, [(index, values, seed), ...].
        duration: Simulated time of each run [s].
        reuse: Reuse a built Diagram across runs whose structural values agree.
    """
    return [dict(run=i, **run_one(scenario, values, seed, duration, reuse=reuse))
            for i, values, seed in runs]


def connect_scheduler(address: str, timeout: float = 3.0):
    """A ``distributed.Client`` of the scheduler at ``address``.

    Raises:
        ValueError: The scheduler cannot be reached (one line).
    """
    from distributed import Client

    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as err:
        raise ValueError(f"cannot reach the Dask scheduler {address!r}: "
                         f"{' '.join(str(err).split()) or type(err).__name__}") from None


def _serial(scenario, batches, duration, reuse):
    for b, runs in batches:
        yield b, run_batch(scenario, runs, duration, reuse)


def _processes(scenario, batches, duration, reuse, workers):
    context = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {pool.submit(run_batch, scenario, runs, duration, reuse): b for b, runs in batches}
        try:
            for f in as_completed(futures):
                yield futures[f], f.result()
        finally:
            for f in futures:
                f.cancel()


def _dask(scenario, batches, duration, reuse, workers, scheduler, client, token):
    from distributed import Client, LocalCluster, as_completed as dask_completed

    cluster = own = None
    if client is None:
        if scheduler is not None:
            client = own = connect_scheduler(scheduler)
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
            client = own = Client(cluster)
    try:
        futures = {client.submit(run_batch, scenario, runs, duration, reuse, key=f"{token}-batch-{b}",
                                 retries=_RETRIES, pure=False): b for b, runs in batches}
        for future, rows in dask_completed(list(futures), with_results=True):
            yield futures[future], rows
    finally:
        if own is not None:
            own.close()
        if cluster is not None:
            cluster.close()


def execute(scenario, batches, duration, *, executor="serial", workers=None, scheduler=None,
            client=None, reuse=True, token="study"):
    """Yields ``(batch index, rows)`` as the batches complete.

    Args:
        scenario: The scenario.
        batches: [(batch index, [(run index, values, seed), ...]), ...].
        duration: Simulated time of each run [s].
        executor: One of :data:`EXECUTORS`.
        workers: Processes (default: the machine's cores).
        scheduler: ``tcp://HOST:PORT`` of a running Dask scheduler (executor ``"dask"``).
        client: A ``distributed.Client`` to use instead (executor ``"dask"``).
        reuse: Let each worker reuse a Diagram built for the same structural values.
        token: Prefix of the Dask task keys.
    """
    if executor == "serial":
        return _serial(scenario, batches, duration, reuse)
    workers = workers or multiprocessing.cpu_count()
    if executor == "processes":
        return _processes(scenario, batches, duration, reuse, workers)
    if executor == "dask":
        return _dask(scenario, batches, duration, reuse, workers, scheduler, client, token)
    raise ValueError(f"executor must be one of {EXECUTORS}, got {executor!r}")
