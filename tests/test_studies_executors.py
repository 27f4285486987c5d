"""The same study gives the same table, to the bit, serially, on processes and on Dask with
1 and 2 workers; a killed Dask worker loses no run; an interrupted study resumed equals one run."""

import os
import signal
import threading

import pandas as pd
import pytest
from distributed import Client, LocalCluster

from drake_manip.studies import Study


def same(a, b):
    pd.testing.assert_frame_equal(a.drop(columns="wall_time"), b.drop(columns="wall_time"),
                                  check_exact=True)


def sweep():
    return Study("limit_sampling", {"omega": "20..120:4", "period": "0.01,0.02", "zeta": "0.5,1"},
                 duration=0.4)


def monte_carlo():
    return Study("one_dof", {"x0": "normal(0,0.2)", "mass_scale": "uniform(0.8,1.2)",
                             "controller": "pd,servo"}, samples=4, seed=11, duration=0.5)


@pytest.fixture(scope="module")
def cluster():
    """One LocalCluster for the module: a worker's first task imports drake_manip (seconds)."""
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield cluster, client


def test_every_executor_gives_the_serial_table(cluster):
    cluster, client = cluster
    studies = (sweep, monte_carlo)
    serial = [make().run() for make in studies]
    for make, table in zip(studies, serial):
        assert len(table) == len(make()) and list(table["run"]) == list(range(len(table)))
        same(table, make().run(executor="processes", workers=2))
        same(table, make().run(executor="dask", client=client))  # 1 worker
    cluster.scale(2)
    client.wait_for_workers(2, timeout=300)
    assert len(client.scheduler_info()["workers"]) == 2
    for make, table in zip(studies, serial):
        same(table, make().run(executor="dask", client=client))


def test_a_killed_worker_loses_no_run(cluster):
    cluster, client = cluster
    study = Study("limit_sampling", {"omega": "10..150:20", "period": "0.005..0.03:10"},
                  duration=0.3, batch_size=5)
    assert len(study) == 200
    serial = study.run()
    cluster.scale(2)
    client.wait_for_workers(2, timeout=300)
    pids = list(client.run(os.getpid).values())
    quarter = threading.Event()

    def progress(done, total):
        if done >= total // 4:
            quarter.set()

    out = {}
    runner = threading.Thread(target=lambda: out.update(
        table=study.run(executor="dask", client=client, progress=progress)))
    runner.start()
    assert quarter.wait(300)
    os.kill(pids[0], signal.SIGKILL)  # mid-study: the other batches are queued or running
    runner.join(600)
    assert not runner.is_alive()
    table = out["table"]
    assert len(table) == 200
    same(serial, table)


class Interrupt(Exception):
    pass


def test_an_interrupted_study_resumed_equals_one_run_through(tmp_path):
    study = Study("one_dof", {"omega": "5:20:6", "x0": "-0.5,0.5"}, duration=0.5, batch_size=3)
    whole = study.run()

    def stop_after_two_batches(done, total):
        if done >= 6:
            raise Interrupt

    with pytest.raises(Interrupt):
        study.run(out=tmp_path, progress=stop_after_two_batches)
    assert len(list((tmp_path / "runs").glob("batch-*.parquet"))) == 2
    assert not (tmp_path / "results.parquet").exists()
    seen = []
    resumed = study.run(out=tmp_path, resume=True, progress=lambda d, t: seen.append(d))
    assert seen[0] == 6  # the two checkpointed batches were not run again
    same(whole, resumed)
    same(whole, pd.read_parquet(tmp_path / "results.parquet"))
    other = Study("one_dof", {"omega": "5:20:7"}, duration=0.5, batch_size=3)
    with pytest.raises(ValueError, match="another study"):
        other.run(out=tmp_path, resume=True)
