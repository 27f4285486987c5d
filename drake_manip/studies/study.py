# A study: a scenario, its parameter grids or distributions, a duration and a seed; its runs and results.
"""A study: many runs of one scenario, and their table of metrics.

:class:`Study` expands its parameters into runs at construction (every
combination of the grids, times ``samples`` Monte Carlo samples of the
distributions), so that a bad specification is an error before anything
runs.  Run i draws its samples from ``SeedSequence(seed, spawn_key=(i, 0))``
and gets the seed of ``SeedSequence(seed, spawn_key=(i, 1))``: the same study
gives the same runs whatever executes them, in whatever order.

:meth:`Study.run` returns a pandas DataFrame, one row per run in run order
(``run``, every parameter's value, ``seed``, the metrics, ``wall_time``,
``error``).  With ``out`` it writes ``study.json`` (the specification and the
versions of Python, drake and this package), each completed batch to
``runs/batch-NNNNN.parquet`` as it arrives, and ``results.parquet`` at the
end; ``resume=True`` re-runs only the batches that have no file.

Example::

    study = Study("limit_sampling", {"omega": "5:50:10", "period": "0.01,0.02"}, duration=1.0)
    table = study.run(executor="dask", workers=2)
"""

from __future__ import annotations

import itertools
import json
import math
import platform
import time
import uuid
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import pandas as pd

from .._checks import check_positive
from .execution import EXECUTORS, connect_scheduler, execute
from .params import Distribution, Grid, parse_values
from .scenarios import get_scenario

__all__ = ["Study", "load_results"]

_SPEC_KEYS = ("scenario", "params", "duration", "samples", "seed", "batch_size")


def _versions() -> dict:
    from .._version import __version__

    try:
        drake = version("drake")
    except PackageNotFoundError:
        drake = "unknown"
    return {"python": platform.python_version(), "drake": drake, "drake_manip": __version__}


def _spec_text(value) -> str:
    return value.spec() if hasattr(value, "spec") else str(value)


class Study:
    """Runs of one scenario over parameter grids and Monte Carlo samples.

    Args:
        scenario: A registered scenario's name (see ``drake-manip scenarios``) or a
            :class:`~drake_manip.studies.scenarios.Scenario`.
        params: ``{name: values}``: text (``"2:40:20"``, ``"1e-3..1e-1:15"``,
            ``"0.8,1.0,1.2"``, ``"uniform(0.8,1.2)"``, ``"normal(0,0.01)"``), a
            number, a list, or a :class:`~drake_manip.studies.params.Grid` or
            distribution.  Parameters not given keep their defaults.
        duration: Simulated time of every run [s] (default: the scenario's).
        samples: Monte Carlo samples per grid point (needed with a distribution).
        seed: The study's seed.
        batch_size: Runs per task (default: about a sixteenth of the runs, at most 25).

    Raises:
        ValueError: An unknown scenario or parameter, an empty range, a value
            outside a parameter's range, a distribution that cannot be sampled
            (on a name parameter, or samples outside the range), a
            distribution without ``samples``, a non-positive duration.
    """

    def __init__(self, scenario, params=None, duration=None, samples=None, seed: int = 0,
                 batch_size=None):
        self.scenario = get_scenario(scenario)
        sc = self.scenario
        self.duration = check_positive("duration", sc.duration if duration is None else duration)
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        self.seed = int(seed)
        self.params = {}
        for name, spec in dict(params or {}).items():
            p = sc.parameter(name)
            value = parse_values(name, spec)
            if isinstance(value, Grid):
                value = Grid(tuple(p.check(v) for v in value.values), value.text)
            elif p.choices or isinstance(p.default, bool):
                raise ValueError(f"parameter {name}: a distribution cannot be sampled for "
                                 f"{p.range_text()}")
            self.params[name] = value
        dists = [n for n, v in self.params.items() if isinstance(v, Distribution)]
        if samples is None:
            if dists:
                raise ValueError(f"give samples for the distributions of {', '.join(dists)}")
            samples = 1
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise ValueError(f"samples must be a positive integer, got {samples!r}")
        self.samples = int(samples)
        self._monte_carlo = bool(dists) or samples > 1
        self.runs = self._expand()
        n = len(self.runs)
        if batch_size is None:
            batch_size = max(1, min(25, math.ceil(n / 16)))
        if isinstance(batch_size, bool) or not isinstance(batch_size, (int, np.integer)) or batch_size < 1:
            raise ValueError(f"batch_size must be a positive integer, got {batch_size!r}")
        self.batch_size = int(batch_size)

    def _expand(self):
        sc = self.scenario
        grids = [(n, v.values) for n, v in self.params.items() if isinstance(v, Grid)]
        dists = [(n, v) for n, v in self.params.items() if isinstance(v, Distribution)]
        runs = []
        for combo in itertools.product(*(vals for _, vals in grids)):
            for _ in range(self.samples):
                i = len(runs)
                values = sc.defaults
                values.update(zip((n for n, _ in grids), combo))
                rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(i, 0)))
                for name, dist in dists:
                    x = dist.sample(rng)
                    try:
                        values[name] = sc.parameter(name).check(x)
                    except ValueError as err:
                        raise ValueError(f"parameter {name}: {dist.spec()} cannot be sampled "
                                         f"within its range: {err}") from None
                run_seed = int(np.random.SeedSequence(self.seed, spawn_key=(i, 1)).generate_state(1)[0])
                runs.append((i, values, run_seed))
        return runs

    # ------------------------------------------------------------------------------------------
    @property
    def spec(self) -> dict:
        """The study's specification (what ``study.json`` records)."""
        return {"scenario": self.scenario.name,
                "params": {n: _spec_text(v) for n, v in self.params.items()},
                "duration": self.duration, "samples": self.samples, "seed": self.seed,
                "batch_size": self.batch_size}

    @property
    def swept(self) -> list[str]:
        """The names of the parameters given a grid of more than one value."""
        return [n for n, v in self.params.items() if isinstance(v, Grid) and len(v.values) > 1]

    @property
    def sampled(self) -> list[str]:
        """The names of the parameters given a distribution."""
        return [n for n, v in self.params.items() if isinstance(v, Distribution)]

    def batches(self) -> list:
        """[(batch index, [(run index, values, seed), ...]), ...]."""
        b = self.batch_size
        return [(k, self.runs[k * b:(k + 1) * b]) for k in range(math.ceil(len(self.runs) / b))]

    def __len__(self):
        return len(self.runs)

    def _table(self, rows) -> pd.DataFrame:
        params = [p.name for p in self.scenario.parameters]
        seeds = {i: s for i, _, s in self.runs}
        values = {i: v for i, v, _ in self.runs}
        records = []
        for r in sorted(rows, key=lambda r: r["run"]):
            rec = {"run": r["run"], **{p: values[r["run"]][p] for p in params},
                   "seed": seeds[r["run"]]}
            rec.update({k: v for k, v in r.items() if k != "run"})
            records.append(rec)
        table = pd.DataFrame.from_records(records)
        tail = [c for c in ("wall_time", "error") if c in table.columns]
        return table[[c for c in table.columns if c not in tail] + tail]

    def run(self, executor: str | None = None, workers=None, *, scheduler=None, client=None, out=None,
            resume: bool = False, reuse: bool = True, progress=None) -> pd.DataFrame:
        """Runs the study and returns its table (one row per run, in run order).

        Args:
            executor: ``"serial"``, ``"processes"`` or ``"dask"`` (default: Dask for
                more than one worker or with a scheduler or client, else serial).
            workers: Worker processes (default: the machine's cores; an embedded
                Dask ``LocalCluster`` of that many workers).
            scheduler: ``tcp://HOST:PORT`` of an existing Dask scheduler.
            client: A ``distributed.Client`` to run on.
            out: A folder for ``study.json``, the checkpoints and ``results.parquet``.
            resume: Keep the batches ``out`` holds already; run only the others.
            reuse: Let a worker reuse a Diagram built for the same structural values.
            progress: ``progress(done_runs, total_runs)`` after each batch.

        Raises:
            ValueError: An unknown executor, bad workers, a scheduler that cannot be
                reached, ``resume`` without ``out`` or into a different study.
        """
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
        if executor is None:
            many = workers is not None and workers > 1
            executor = "dask" if many or scheduler is not None or client is not None else "serial"
        if executor not in EXECUTORS:
            raise ValueError(f"executor must be one of {EXECUTORS}, got {executor!r}")
        if (scheduler is not None or client is not None) and executor != "dask":
            raise ValueError("a scheduler or client needs executor='dask'")
        if resume and out is None:
            raise ValueError("resume needs out, the folder of the interrupted study")
        own_client = None
        if scheduler is not None and client is None:
            client = own_client = connect_scheduler(scheduler)
        start = time.perf_counter()
        rows, done = [], set()
        folder = None
        try:
            if out is not None:
                folder = Path(out)
                self._open(folder, resume)
                if resume:
                    for path in sorted((folder / "runs").glob("batch-*.parquet")):
                        done.add(int(path.stem.split("-")[1]))
                        rows.extend(pd.read_parquet(path).to_dict("records"))
            pending = [(b, runs) for b, runs in self.batches() if b not in done]
            token = f"study-{self.scenario.name}-{uuid.uuid4().hex[:12]}"
            if progress is not None:
                progress(len(rows), len(self.runs))
            for b, batch_rows in execute(self.scenario, pending, self.duration, executor=executor,
                                         workers=workers, client=client, reuse=reuse, token=token):
                if folder is not None:
                    part = pd.DataFrame.from_records(batch_rows)
                    tmp = folder / "runs" / f".batch-{b:05d}.parquet"
                    part.to_parquet(tmp, index=False)
                    tmp.replace(folder / "runs" / f"batch-{b:05d}.parquet")
                rows.extend(batch_rows)
                if progress is not None:
                    progress(len(rows), len(self.runs))
        finally:
            if own_client is not None:
                own_client.close()
        table = self._table(rows)
        if folder is not None:
            table.to_parquet(folder / "results.parquet", index=False)
            info = json.loads((folder / "study.json").read_text())
            info.update(completed=True, runs=len(table), executor=executor, workers=workers,
                        wall_time=time.perf_counter() - start)
            (folder / "study.json").write_text(json.dumps(info, indent=2) + "\n")
        return table

    def _open(self, folder: Path, resume: bool):
        record = folder / "study.json"
        if resume:
            if not record.exists():
                raise ValueError(f"nothing to resume in {str(folder)!r}: it has no study.json")
            saved = json.loads(record.read_text())
            if {k: saved["spec"].get(k) for k in _SPEC_KEYS} != self.spec:
                raise ValueError(f"cannot resume {str(folder)!r}: it holds another study "
                                 f"({saved['spec']})")
            return
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "runs").mkdir(exist_ok=True)
        for old in (folder / "runs").glob("batch-*.parquet"):
            old.unlink()
        record.write_text(json.dumps({"spec": self.spec, "versions": _versions(),
                                      "completed": False}, indent=2) + "\n")


def load_results(folder) -> tuple[pd.DataFrame, dict]:
    """``(results, study.json)`` of a study written to ``folder``."""
    folder = Path(folder)
    return pd.read_parquet(folder / "results.parquet"), json.loads((folder / "study.json").read_text())
