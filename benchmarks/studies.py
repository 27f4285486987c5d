# Study throughput (serial, processes, Dask with 1 and 2 workers) and the per-run cost of the scenarios.
"""Benchmarks of :mod:`drake_manip.studies`, as ratios measured in one run.

Usage::

    python -m benchmarks.studies                 # the full run, a few minutes on two cores
    python -m benchmarks.studies --config quick  # small sizes (a smoke run)

Measures, and writes ``studies_results.json`` and the "Studies" section of
``RESULTS.md`` (between its ``<!-- studies -->`` markers):

1. **Throughput**: runs per second of a 400-run sweep of the ``one_dof``
   scenario and of the 7-DOF ``computed_torque`` scenario, serially, on two
   local processes, and on an embedded Dask ``LocalCluster`` of 1 and 2
   workers (started, and warmed by one task, before the clock starts;
   the start-up is reported apart).  Targets: Dask 1 worker >= 0.9 x serial,
   2 workers >= 1.7 x serial.
2. **Rebuild**: the per-run cost of a study whose runs differ only in a
   context value, with the worker reusing its Diagram and rebuilding it each run.
3. **Per-run cost**: each scenario's run (``run_one``: context, simulation,
   metrics) against the simulation of the same loop built from Drake's C++
   primitives alone, for the same result (target <= 2x).  The 1-DOF
   references are ``build_one_dof_loop(primitives=True)`` simulated bare; the
   computed-torque reference is the loop with Drake's
   ``InverseDynamicsController``.  The Python-system 1-DOF loop
   (``primitives=False``) is measured beside them.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import re
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
MARK_BEGIN, MARK_END = "<!-- studies -->", "<!-- /studies -->"

CONFIGS = {
    "full": dict(runs=400, one_dof_duration=0.5, arm_duration=0.05, repetitions=3,
                 cost_duration=3.0),
    "quick": dict(runs=40, one_dof_duration=0.2, arm_duration=0.02, repetitions=1,
                  cost_duration=0.5),
}


def _sweeps(cfg):
    from drake_manip.studies import Study

    n = cfg["runs"]
    side = int(round(np.sqrt(n)))
    one = Study("one_dof", {"omega": f"2:40:{side}", "x0": f"-0.5:0.5:{n // side}"},
                duration=cfg["one_dof_duration"])
    arm = Study("computed_torque", {"model": "iiwa14", "omega": "5,10",
                                    "initial_error": f"-0.2:0.2:{n // 2}"},
                duration=cfg["arm_duration"])
    return {"one_dof": one, "computed_torque_7dof": arm}


def _same(a, b):
    cols = [c for c in a.columns if c != "wall_time"]
    return bool(a[cols].equals(b[cols]))


def throughput(cfg) -> dict:
    """Runs per second of each sweep on each executor, and the check that the tables agree."""
    from distributed import Client, LocalCluster

    from drake_manip.studies import clear_cache

    out = {}
    clusters = {}
    for workers in (1, 2):
        start = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
        client.run(lambda: __import__("drake_manip.studies.builtin"))
        clusters[workers] = (cluster, client, time.perf_counter() - start)
    try:
        for name, study in _sweeps(cfg).items():
            rows = {}
            reference = None
            for rep in range(cfg["repetitions"]):
                for label, kwargs in (("serial", {}), ("processes, 2", dict(executor="processes", workers=2)),
                                      ("dask, 1 worker", dict(executor="dask", client=clusters[1][1])),
                                      ("dask, 2 workers", dict(executor="dask", client=clusters[2][1]))):
                    clear_cache()
                    t = time.perf_counter()
                    table = study.run(**kwargs)
                    seconds = time.perf_counter() - t
                    if reference is None:
                        reference = table
                    rows.setdefault(label, dict(seconds=[], identical=True))
                    rows[label]["seconds"].append(seconds)
                    rows[label]["identical"] &= _same(reference, table)
            serial = np.median(rows["serial"]["seconds"])
            for label, r in rows.items():
                s = float(np.median(r["seconds"]))
                r.update(median_seconds=s, runs_per_second=len(study) / s,
                         relative_to_serial=float(serial / s))
            out[name] = dict(runs=len(study), duration=study.duration, batch_size=study.batch_size,
                             executors=rows)
    finally:
        for cluster, client, _ in clusters.values():
            client.close()
            cluster.close()
    out["cluster_start_seconds"] = {str(w): c[2] for w, c in clusters.items()}
    return out


def rebuild_cost(cfg) -> dict:
    """Per-run seconds with the Diagram reused and rebuilt, for runs differing in x0 only."""
    from drake_manip.studies import Study, clear_cache

    out = {}
    for name, study in (("one_dof", Study("one_dof", {"x0": "-0.5:0.5:40"}, duration=0.2)),
                        ("computed_torque_7dof",
                         Study("computed_torque", {"model": "iiwa14", "initial_error": "-0.2:0.2:10"},
                               duration=0.02))):
        times = {}
        for reuse in (True, False):
            clear_cache()
            t = time.perf_counter()
            study.run(reuse=reuse)
            times["reuse" if reuse else "rebuild"] = (time.perf_counter() - t) / len(study)
        times["rebuild_adds_per_run"] = times["rebuild"] - times["reuse"]
        out[name] = times
    return out


def _time(fn, repetitions):
    best = []
    for _ in range(repetitions):
        t = time.perf_counter()
        fn()
        best.append(time.perf_counter() - t)
    return float(np.median(best))


def per_run_cost(cfg) -> dict:
    """Each scenario's run against the bare simulation of its loop from Drake's C++ primitives."""
    from pydrake.systems.controllers import InverseDynamicsController

    from drake_manip.loops import build_computed_torque_loop, build_one_dof_loop
    from drake_manip.robots import make_plant
    from drake_manip.studies import get_scenario, run_one

    d = cfg["cost_duration"]
    reps = max(3, cfg["repetitions"])
    out = {}
    cases = {
        "one_dof (servo, omega = 10)": ("one_dof", dict(omega=10.0), dict(
            controller="servo", omega=10.0, desired=1.0, log_period=1e-3)),
        "limit_sampling (T = 0.02 s)": ("limit_sampling", dict(omega=10.0, period=0.02), dict(
            controller="servo", omega=10.0, desired=1.0, sampling_period=0.02, log_period=0.01,
            plant_params=dict(effort_limit=1e12))),
        "limit_delay (0.05 s)": ("limit_delay", dict(omega=10.0, delay=0.05), dict(
            controller="servo", omega=10.0, desired=1.0, delay=0.05, delay_steps=20,
            log_period=0.01, plant_params=dict(effort_limit=1e12))),
        "limit_resonance (k = 16)": ("limit_resonance", dict(omega=4.0), dict(
            model="flexible_joint", controller="servo", omega=4.0, desired=1.0, log_period=2e-3,
            plant_params=dict(effort_limit=1e12))),
    }
    for label, (name, given, loop_kwargs) in cases.items():
        sc = get_scenario(name)
        values = dict(sc.defaults, **given)
        run_one(sc, values, 0, d)  # builds and caches the Diagram
        scenario_s = _time(lambda: run_one(sc, values, 0, d), reps)
        prim = build_one_dof_loop(primitives=True, **loop_kwargs)
        python = build_one_dof_loop(primitives=False, **loop_kwargs)
        prim_s = _time(lambda: prim.simulate(d, **sc.simulate), reps)
        python_s = _time(lambda: python.simulate(d, **sc.simulate), reps)
        a, b = prim.simulate(d)["state"].values, python.simulate(d)["state"].values
        out[label] = dict(scenario_seconds=scenario_s, primitives_seconds=prim_s,
                          python_systems_seconds=python_s, ratio=scenario_s / prim_s,
                          python_ratio=python_s / prim_s,
                          max_state_difference=float(np.max(np.abs(a - b))))
    for model in ("two_link_arm", "iiwa14"):
        sc = get_scenario("computed_torque")
        values = dict(sc.defaults, model=model, initial_error=0.1)
        run_one(sc, values, 0, d)
        scenario_s = _time(lambda: run_one(sc, values, 0, d), reps)
        robot, _ = make_plant(model)
        n = robot.num_positions()
        kp, kv = np.full(n, 100.0), np.full(n, 20.0)
        drake = build_computed_torque_loop(
            model, controller=InverseDynamicsController(robot, kp, np.zeros(n), kv, True),
            log_period=1e-3)
        ours = build_computed_torque_loop(model, omega=10.0, zeta=1.0, log_period=1e-3)
        q0 = drake.plant.GetPositions(drake.plant.CreateDefaultContext()) + 0.1  # as the scenario
        drake_s = _time(lambda: drake.simulate(d, positions=q0), reps)
        diff = float(np.max(np.abs(drake.simulate(d, positions=q0)["state"].values
                                   - ours.simulate(d, positions=q0)["state"].values)))
        out[f"computed_torque ({model})"] = dict(scenario_seconds=scenario_s,
                                                 primitives_seconds=drake_s,
                                                 ratio=scenario_s / drake_s,
                                                 max_state_difference=diff)
    return out


def _section(results) -> str:
    lines = [MARK_BEGIN, "## Studies (issue 10)", "",
             f"Written by `python -m benchmarks.studies` on {results['date']}; configuration "
             f"`{results['config']}`; load average before {results['load_before']}, after "
             f"{results['load_after']}; {results['cpus']} cores.", "",
             "### Throughput: runs per second of a sweep", "",
             "| sweep | runs | simulated s per run | executor | runs / s | x serial | same table |",
             "|---|---|---|---|---|---|---|"]
    for name in ("one_dof", "computed_torque_7dof"):
        t = results["throughput"][name]
        for label, r in t["executors"].items():
            lines.append(f"| {name} | {t['runs']} | {t['duration']:g} | {label} | "
                         f"{r['runs_per_second']:.3g} | {r['relative_to_serial']:.2f} | "
                         f"{'yes' if r['identical'] else 'NO'} |")
    starts = results["throughput"]["cluster_start_seconds"]
    lines += ["", f"Cluster start-up and first import (not in the times above): "
              f"1 worker {starts['1']:.1f} s, 2 workers {starts['2']:.1f} s.", "",
              "| target | bound | measured | met |", "|---|---|---|---|"]
    for name in ("one_dof", "computed_torque_7dof"):
        ex = results["throughput"][name]["executors"]
        for label, bound in (("dask, 1 worker", 0.9), ("dask, 2 workers", 1.7)):
            m = ex[label]["relative_to_serial"]
            lines.append(f"| {name}: {label} / serial | >= {bound} | {m:.2f} | "
                         f"{'met' if m >= bound else 'NOT met'} |")
    lines += ["", "### Rebuilding a Diagram per run", "",
              "| scenario | reuse [ms / run] | rebuild [ms / run] | rebuilding adds [ms / run] |",
              "|---|---|---|---|"]
    for name, r in results["rebuild"].items():
        lines.append(f"| {name} | {1e3 * r['reuse']:.1f} | {1e3 * r['rebuild']:.1f} | "
                     f"{1e3 * r['rebuild_adds_per_run']:.1f} |")
    lines += ["", f"### Per-run cost against Drake's C++ primitives ({results['cost_duration']:g} s runs)", "",
              "| scenario | scenario run [s] | C++ primitives [s] | ratio (<= 2) | Python systems / primitives | max state difference |",
              "|---|---|---|---|---|---|"]
    for name, r in results["per_run_cost"].items():
        py = f"{r['python_ratio']:.2f}" if "python_ratio" in r else "-"
        lines.append(f"| {name} | {r['scenario_seconds']:.3f} | {r['primitives_seconds']:.3f} | "
                     f"{r['ratio']:.2f} {'met' if r['ratio'] <= 2 else 'NOT met'} | {py} | "
                     f"{r['max_state_difference']:.2g} |")
    lines += ["", "Reading: see NOTES.md, \"Studies\".", MARK_END]
    return "\n".join(lines) + "\n"


def write_section(results, path: Path):
    text = path.read_text() if path.exists() else ""
    section = _section(results)
    if MARK_BEGIN in text:
        text = re.sub(re.escape(MARK_BEGIN) + ".*?" + re.escape(MARK_END) + "\n?", section, text,
                      flags=re.S)
    else:
        text = text.rstrip("\n") + "\n\n" + section
    path.write_text(text)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", choices=sorted(CONFIGS), default="full")
    parser.add_argument("--out", default=str(HERE), help="folder of RESULTS.md")
    args = parser.parse_args(argv)
    cfg = CONFIGS[args.config]
    load_before = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    results = dict(config=args.config, cpus=os.cpu_count(), python=platform.python_version(),
                   date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), load_before=load_before,
                   cost_duration=cfg["cost_duration"])
    results["per_run_cost"] = per_run_cost(cfg)
    results["rebuild"] = rebuild_cost(cfg)
    results["throughput"] = throughput(cfg)
    results["load_after"] = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "studies_results.json").write_text(json.dumps(results, indent=2) + "\n")
    write_section(results, out / "RESULTS.md")
    print(_section(results))


if __name__ == "__main__":
    main()
