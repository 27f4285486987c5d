# The benchmark's sections: controllers against Drake's, speed levers, bdsim at equal accuracy, scaling.
"""Each section function takes a :class:`benchmarks.run.Config` and returns a JSON-able dict.

A section never reports a ratio between runs that do not compute the same thing:
closed loops are checked against Drake's ``InverseDynamicsController`` on the final
state, and the bdsim comparison against Drake's M(q), g(q) and trajectory and against
the reference solution, before any ratio is formed.
"""

from __future__ import annotations

import numpy as np

from . import accuracy, timing
from .levers import LEVERS, lever_factory
from .tasks import ArmSpec, TrackingTask, arm_with_dofs, build_loop, two_link_arm
from .variants import (OSC_CIRCLE, OSC_TWO_LINK_POSTURE, cpp_computed_torque,
                       drake_inverse_dynamics, nested_parts_computed_torque, ours_computed_torque,
                       ours_operational_space, python_servo_cpp_inverse_dynamics)

__all__ = ["DRAKE", "OPEN", "OURS_CT", "OURS_OSC", "REST", "arms", "bdsim_section", "controllers_section",
           "levers_section", "operational_space_section", "scaling_section"]

OPEN = "open loop (zero torque, falls)"
REST = "open loop at rest (zero torque, no gravity)"
DRAKE = "Drake InverseDynamicsController (C++)"
OURS_CT = "ours: ComputedTorqueController"
OURS_CT_SAMPLED = "ours: ComputedTorqueController, sampled at 1 kHz"
PY_CT = "Python computed torque, one LeafSystem (benchmarks.levers)"
CPP_CT = "Drake primitives: MatrixGain servo + C++ InverseDynamics"
PY_SERVO_CPP_ID = "ours: UnitMassServo + C++ InverseDynamics"
NESTED_CT = "ours: LinearUnitMassServo + JointSpaceDecoupling (nested Diagrams)"
OURS_OSC = "ours: OperationalSpaceController"
OSC_UNHANDLED = "ours: OSC, pose task, circle, singularity and joint-limit handling off"
OSC_TRACKING_LIMIT = 0.05
"""Largest final task error (m, rad) for an operational-space run to count as tracking.

With a perfect model the error of a continuous loop stays below 1e-8; a discrete plant
leaves an error of first order in its step (on the 7-DOF pose task about 1e-2 rad of
orientation at 1 kHz, 1e-3 rad at 10 kHz), so this only rejects a run that lost the task."""

DRAKE_SCHEMES = ("runge_kutta3", "bogacki_shampine3", "runge_kutta5")
"""Drake's error-controlled explicit integrators tried at equal accuracy."""
DRAKE_FIXED_STEP_SCHEMES = ("runge_kutta5",)
"""Drake's integrators also tried without error control (fixed step) at equal accuracy."""
BDSIM_SOLVERS = ("RK45", "DOP853", "LSODA")
"""scipy solve_ivp methods tried for bdsim at equal accuracy."""

PLANTS = {"discrete 1 kHz": 1e-3, "continuous": 0.0}
SAME_LAW_TOLERANCE = {"discrete 1 kHz": 1e-6, "continuous": 1e-3}
"""Largest final-position difference from Drake's controller (rad) for the same law."""
SAMPLED_TOLERANCE = 1e-2
"""A sampled controller holds its torque one period: its final state differs a little more."""


def arms() -> dict[int, ArmSpec | None]:
    """The arms of the benchmarks by number of joints: 2, 7 (a shipped 7-DOF model), 14 (two of it)."""
    seven = arm_with_dofs(7)
    return {2: two_link_arm(), 7: seven,
            14: None if seven is None else ArmSpec(seven.model, copies=2)}


def _closure(loop, duration, finals):
    def run():
        wall, cpu, simulator = loop.run(duration)
        finals[loop.name] = loop.positions(simulator)
        return wall, cpu

    return run


def _variant_table(factories: dict, task: TrackingTask, time_step: float):
    """Builds the loops of the available variants; returns (loops, unavailable reasons).

    The variant named :data:`REST` is the open loop without gravity: the arm stays at rest,
    so a discrete plant's step costs what it costs in a loop that tracks (a falling 7-DOF
    arm runs into its joint limits, whose constraints cost more than a controller).
    """
    loops, missing = {}, {}
    for name, (factory, reason) in factories.items():
        if reason is not None:
            missing[name] = reason
            continue
        try:
            loops[name] = build_loop(task, factory, time_step=time_step, name=name,
                                     gravity=name != REST)
        except Exception as err:  # a controller that cannot be built here is reported, not fatal
            missing[name] = f"could not be built: {type(err).__name__}: {err}"
    return loops, missing


def _measure(loops: dict, duration: float, cfg, seed: int):
    finals: dict = {}
    runs = {name: _closure(loop, duration, finals) for name, loop in loops.items()}
    samples = timing.interleaved(runs, repetitions=cfg.repetitions, warmup=cfg.warmup, seed=seed)
    return samples, finals


def controllers_section(cfg) -> dict:
    """Issue 6 items 1 and 2: ours against Drake's controller, and everyone over the open-loop floor."""
    ct, ct_reason = ours_computed_torque()
    ct_sampled, _ = ours_computed_torque(sampling_period=1e-3)
    cases, not_measured = [], []
    for dofs, arm in arms().items():
        if dofs == 14:
            continue
        if arm is None:
            not_measured.append(f"{dofs}-DOF arm: no {dofs}-DOF model is shipped in models/ yet")
            continue
        task = TrackingTask.for_arm(arm)
        for plant_kind, time_step in PLANTS.items():
            factories = {OPEN: (None, None)}
            if time_step > 0.0:
                factories[REST] = (None, None)
            factories.update({DRAKE: (drake_inverse_dynamics, None), OURS_CT: (ct, ct_reason)})
            if time_step > 0.0:
                factories[OURS_CT_SAMPLED] = (ct_sampled, ct_reason)
            factories[PY_CT] = (lever_factory(), None)
            factories[PY_SERVO_CPP_ID] = (python_servo_cpp_inverse_dynamics, None)
            factories[NESTED_CT] = (nested_parts_computed_torque, None)
            factories[CPP_CT] = (cpp_computed_torque, None)
            loops, missing = _variant_table(factories, task, time_step)
            samples, finals = _measure(loops, cfg.duration, cfg, seed=dofs)
            variants = {}
            for name, loop in loops.items():
                s = samples[name].summary()
                entry = {"wall": s["wall"], "cpu": s["cpu"], "repetitions": s["n"],
                         "real_time_factor": cfg.duration / s["wall"]["median"]}
                if name not in (OPEN, REST):
                    diff = float(np.abs(finals[name] - finals[DRAKE]).max())
                    tol = SAMPLED_TOLERANCE if name == OURS_CT_SAMPLED else SAME_LAW_TOLERANCE[plant_kind]
                    entry["final_difference_from_drake"] = diff
                    entry["same_result"] = diff <= tol
                    entry["ratio_to_drake"] = (timing.paired(samples[name], samples[DRAKE])
                                               if diff <= tol else None)
                    entry["overhead_over_open_loop"] = timing.paired(
                        samples[name], samples[OPEN], how="overhead")
                    if REST in samples:
                        entry["overhead_over_rest"] = timing.paired(
                            samples[name], samples[REST], how="overhead")
                variants[name] = entry
            for name, reason in missing.items():
                variants[name] = {"unavailable": reason}
            steps = int(round(cfg.duration / time_step)) if time_step > 0 else None
            cases.append({"arm": arm.label, "dofs": dofs, "plant": plant_kind,
                          "duration": cfg.duration, "steps": steps, "variants": variants})
    return {"cases": cases, "not_measured": not_measured}


def levers_section(cfg) -> dict:
    """Issue 6 "How to get there": each lever's effect, as the ratio to the implementation with all levers."""
    ct, ct_reason = ours_computed_torque()
    out = []
    for dofs, arm in arms().items():
        if dofs == 14 or arm is None:
            continue
        task = TrackingTask.for_arm(arm)
        factories = {REST: (None, None), DRAKE: (drake_inverse_dynamics, None)}
        for name, switches in LEVERS.items():
            factories[name] = (lever_factory(**switches), None)
        factories[PY_SERVO_CPP_ID] = (python_servo_cpp_inverse_dynamics, None)
        factories[CPP_CT] = (cpp_computed_torque, None)
        factories[OURS_CT] = (ct, ct_reason)
        loops, missing = _variant_table(factories, task, 1e-3)
        samples, finals = _measure(loops, cfg.lever_duration, cfg, seed=100 + dofs)
        steps = int(round(cfg.lever_duration / 1e-3))
        base = samples["all levers"]
        variants = {}
        for name in loops:
            s = samples[name].summary()
            entry = {"wall": s["wall"], "cpu": s["cpu"]}
            if name != REST:
                diff = float(np.abs(finals[name] - finals[DRAKE]).max())
                entry["final_difference_from_drake"] = diff
                entry["ratio_to_all_levers"] = timing.paired(samples[name], base)
                entry["ratio_to_drake"] = timing.paired(samples[name], samples[DRAKE])
                per_step = timing.paired(samples[name], samples[REST], how="difference")
                entry["cost_per_step_us"] = {k: {q: v * 1e6 / steps for q, v in d.items()
                                                 if q != "spread"}
                                             for k, d in per_step.items()}
            variants[name] = entry
        for name, reason in missing.items():
            variants[name] = {"unavailable": reason}
        out.append({"arm": arm.label, "dofs": dofs, "plant": "discrete 1 kHz",
                    "duration": cfg.lever_duration, "steps": steps, "variants": variants})
    return {"cases": out}


def scaling_section(cfg) -> dict:
    """Issue 6 item 5: controller cost per step for 2, 7 and 14 joints, and the fitted exponent."""
    ct, ct_reason = ours_computed_torque()
    controllers = {DRAKE: (drake_inverse_dynamics, None), OURS_CT: (ct, ct_reason),
                   PY_CT: (lever_factory(), None), CPP_CT: (cpp_computed_torque, None)}
    osc, osc_reason = ours_operational_space(duration=cfg.scaling_duration + 1.0)
    points, not_measured = {}, []
    steps = int(round(cfg.scaling_duration / 1e-3))
    for dofs, arm in arms().items():
        if arm is None:
            not_measured.append(f"{dofs} DOF: no 7-DOF model is shipped in models/ yet")
            continue
        task = TrackingTask.for_arm(arm)
        loops, missing = _variant_table({REST: (None, None), **controllers}, task, 1e-3)
        # The operational-space task starts from its own posture (q = 0 of the two-link arm is
        # singular); the discrete plant's step costs the same from any state (no contact).
        if osc_reason is None:
            osc_loops, osc_missing = _variant_table({OURS_OSC: (osc, None)}, _osc_task(arm), 1e-3)
            loops.update(osc_loops)
            missing.update(osc_missing)
        else:
            missing[OURS_OSC] = osc_reason
        samples, _ = _measure(loops, cfg.scaling_duration, cfg, seed=200 + dofs)
        for name in (*controllers, OURS_OSC):
            if name in missing:
                points.setdefault(name, {})[dofs] = {"unavailable": missing[name]}
                continue
            d = timing.paired(samples[name], samples[REST], how="difference")["wall"]
            points.setdefault(name, {})[dofs] = {
                "arm": arm.label, "cost_per_step_us": d["median"] * 1e6 / steps,
                "q1_us": d["q1"] * 1e6 / steps, "q3_us": d["q3"] * 1e6 / steps,
                "open_loop_per_step_us": samples[REST].summary()["wall"]["median"] * 1e6 / steps}
    fits = {}
    for name, by_dofs in points.items():
        xs = [n for n, p in by_dofs.items() if "cost_per_step_us" in p and p["cost_per_step_us"] > 0]
        if len(xs) >= 2:
            ys = [by_dofs[n]["cost_per_step_us"] for n in xs]
            slope, intercept = np.polyfit(np.log(xs), np.log(ys), 1)
            fits[name] = {"exponent": float(slope), "coefficient_us": float(np.exp(intercept)),
                          "dofs": xs}
    return {"points": {k: {str(n): p for n, p in v.items()} for k, v in points.items()},
            "fits": fits, "steps": steps, "duration": cfg.scaling_duration,
            "not_measured": not_measured}


def _osc_task(arm):
    nominal = OSC_TWO_LINK_POSTURE if arm == two_link_arm() else None
    return TrackingTask.for_arm(arm, nominal=nominal)


OSC_VARIANTS = {
    OURS_OSC: {},
    "ours: OSC, pose task, circle from Drake's C++ TrajectorySource": {"source": "cpp"},
    "ours: OSC, pose task, goal held by a C++ source": {"moving": False},
    "ours: OSC, position task (3 axes), circle": {"axes": "position"},
    OSC_UNHANDLED: {"handling": False},
}
"""The operational-space runs: the headline task, then one of its parts changed."""


def operational_space_section(cfg) -> dict:
    """Issue 6 items 2 and 3: operational space control of the 7-DOF arm at 1 kHz, real-time factor."""
    arm = arms()[7]
    if arm is None:
        return {"not_measured": "no 7-DOF model is shipped in models/ yet"}
    factories = {REST: (None, None)}
    for name, options in OSC_VARIANTS.items():
        factories[name] = ours_operational_space(duration=cfg.duration + 1.0, **options)
    if factories[OURS_OSC][1] is not None:
        return {"not_measured": factories[OURS_OSC][1]}
    task = _osc_task(arm)
    loops, missing = _variant_table(factories, task, 1e-3)
    if OURS_OSC in missing:
        return {"not_measured": missing[OURS_OSC]}
    errors: dict = {}

    def osc_run(name):
        def run():
            loop = loops[name]
            wall, cpu, simulator = loop.run(cfg.duration)
            context = loop.controller.GetMyContextFromRoot(simulator.get_context())
            error = loop.controller.GetOutputPort("task_error_0").Eval(context)
            errors.setdefault(name, []).append(float(np.abs(error[: error.size // 2]).max()))
            return wall, cpu
        return run

    # Drake's C++ InverseDynamicsController on the same arm and plant: the reference of the
    # OSC's cost with and without the handling, timed in the same interleaved run.
    drake_loop, drake_missing = _variant_table({DRAKE: (drake_inverse_dynamics, None)},
                                               TrackingTask.for_arm(arm), 1e-3)
    missing.update(drake_missing)
    runs = {REST: lambda: loops[REST].run(cfg.duration)[:2]}
    runs.update({name: osc_run(name) for name in loops if name != REST})
    if DRAKE in drake_loop:
        runs[DRAKE] = lambda: drake_loop[DRAKE].run(cfg.duration)[:2]
    samples = timing.interleaved(runs, repetitions=cfg.repetitions, warmup=cfg.warmup, seed=400)
    variants = {}
    for name in loops:
        if name == REST:
            continue
        tracks = max(errors[name]) <= OSC_TRACKING_LIMIT
        rtf = timing.summarize(cfg.duration / np.asarray(samples[name].wall))
        variants[name] = {
            "wall": samples[name].summary()["wall"], "cpu": samples[name].summary()["cpu"],
            "final_task_error": max(errors[name]), "tracks": tracks,
            "real_time_factor": rtf if tracks else None,
            "ratio_to_headline": timing.paired(samples[name], samples[OURS_OSC]),
            "overhead_over_rest": timing.paired(samples[name], samples[REST], how="overhead")}
        if DRAKE in samples:
            variants[name]["ratio_to_drake"] = timing.paired(samples[name], samples[DRAKE])
    head = variants[OURS_OSC]
    handling_cost = None
    if DRAKE in samples and OSC_UNHANDLED in variants:
        # The growth of the ratio to Drake, (on / Drake) / (off / Drake) - 1 = on / off - 1,
        # paired per repetition (Drake's run cancels), then its median and quartiles.
        on, off = (variants[n]["ratio_to_drake"]["wall"]["median"] for n in (OURS_OSC, OSC_UNHANDLED))
        growth = timing.paired(samples[OURS_OSC], samples[OSC_UNHANDLED], how="overhead")["wall"]
        handling_cost = {"ratio_to_drake_handling_on": on, "ratio_to_drake_handling_off": off,
                         "growth": growth["median"], "growth_q1": growth["q1"],
                         "growth_q3": growth["q3"], "limit": 0.10}
    return {"arm": arm.label, "plant": "discrete 1 kHz", "duration": cfg.duration,
            "task": "end-effector pose (6 axes), circle of radius "
                    f"{OSC_CIRCLE['radius']} m in {OSC_CIRCLE['period']} s, orientation held, "
                    "null-space posture",
            "open_loop_at_rest_wall": samples[REST].summary()["wall"], "variants": variants,
            "handling_cost": handling_cost,
            "unavailable": missing, **{k: head[k] for k in ("wall", "cpu", "final_task_error",
                                                            "tracks", "real_time_factor",
                                                            "overhead_over_rest")}}


def bdsim_section(cfg) -> dict:
    """Issue 6 item 4: the two-link computed-torque task in bdsim and in Drake, at equal accuracy."""
    from . import bdsim_task

    reason = bdsim_task.unavailable()
    if reason is not None:
        return {"not_measured": f"bdsim is not installed: {reason}"}
    task = TrackingTask.for_arm(two_link_arm())
    robot = bdsim_task.rtb_two_link_arm()
    check = bdsim_task.physics_check(task, robot)
    agree = all(check[k] <= 1e-9 * max(1.0, check["scale"][k])
                for k in ("mass_matrix", "gravity", "bias", "trajectory"))
    result = {"physics_check": check, "physics_agree": agree, "limit": cfg.accuracy_limit,
              "duration": cfg.bdsim_duration, "versions": bdsim_task.versions()}
    if not agree:
        result["refused"] = "bdsim's arm or trajectory differs from Drake's: no ratio reported"
        return result
    times = accuracy.sample_times(cfg.bdsim_duration)
    ct, ct_reason = ours_computed_torque()
    factories = {DRAKE: (drake_inverse_dynamics, None), OURS_CT: (ct, ct_reason),
                 PY_CT: (lever_factory(), None)}
    loops, missing = _variant_table(factories, task, 0.0)
    result["unavailable"] = missing
    result["reference_check"] = accuracy.reference_check(loops[DRAKE], times)
    bd = bdsim_task.BdsimLoop(task, robot)
    settings = {"bdsim": accuracy.bdsim_settings(bd, times, limit=cfg.accuracy_limit,
                                                 ladder=cfg.ladder, solvers=BDSIM_SOLVERS)}
    for name, loop in loops.items():
        settings[name] = accuracy.drake_settings(loop, times, limit=cfg.accuracy_limit,
                                                 ladder=cfg.ladder, schemes=DRAKE_SCHEMES)
        settings[name].update(accuracy.drake_fixed_step_settings(
            loop, times, limit=cfg.accuracy_limit, schemes=DRAKE_FIXED_STEP_SCHEMES,
            steps=cfg.fixed_steps))
    result["settings"] = settings
    from pydrake.systems.analysis import SimulatorConfig

    runs, errors, evaluations = {}, {}, {}
    interval = float(times[1] - times[0])

    def drake_config(method, found):
        if method.endswith(" fixed step"):
            scheme = method[: -len(" fixed step")]
            return SimulatorConfig(**accuracy.fixed_step_config(scheme, interval, found["tolerance"]))
        return SimulatorConfig(integration_scheme=method, accuracy=found["tolerance"])

    def setting_label(method, found):
        if method.endswith(" fixed step"):
            return (f"{method[: -len(' fixed step')]}, fixed step {found['step']:.4g} s "
                    f"({found['tolerance']} per sample interval)")
        return f"{method} at {found['tolerance']:g}"

    def drake_run(loop, config, key):
        def run():
            wall, cpu, q = loop.sampled_run(times, config)
            errors.setdefault(key, []).append(accuracy.max_error(q, task, times))
            evaluations[key] = loop.last_stats["derivative_evaluations"]
            return wall, cpu
        return run

    def bdsim_run(solver, tol, key):
        def run():
            wall, cpu, q = bd.sampled_run(times, solver=solver, rtol=tol, atol=tol)
            errors.setdefault(key, []).append(accuracy.max_error(q, task, times))
            evaluations[key] = bd.last_stats["derivative_evaluations"]
            return wall, cpu
        return run

    owner = {}
    for simulator, per_method in settings.items():
        for method, found in per_method.items():
            if found["tolerance"] is None:
                continue
            if simulator == "bdsim":
                key = f"{simulator} | {method} at {found['tolerance']:g}"
                runs[key] = bdsim_run(method, found["tolerance"], key)
            else:
                key = f"{simulator} | {setting_label(method, found)}"
                runs[key] = drake_run(loops[simulator], drake_config(method, found), key)
            owner[key] = simulator
    samples = timing.interleaved(runs, repetitions=cfg.bdsim_repetitions, warmup=cfg.warmup,
                                 seed=300)
    candidates = {}
    for key, s in samples.items():
        summary = s.summary()
        candidates[key] = {"simulator": owner[key], "wall": summary["wall"], "cpu": summary["cpu"],
                           "max_error": float(max(errors[key])),
                           "derivative_evaluations": evaluations.get(key),
                           "within_limit": bool(max(errors[key]) <= cfg.accuracy_limit)}
    result["candidates"] = candidates

    def best(simulator):
        keys = [k for k, c in candidates.items() if c["simulator"] == simulator and c["within_limit"]]
        return min(keys, key=lambda k: candidates[k]["wall"]["median"]) if keys else None

    bdsim_best = best("bdsim")
    result["bdsim_best"] = bdsim_best
    speedups = {}
    for name in loops:
        ours = best(name)
        if ours is None or bdsim_best is None:
            speedups[name] = None
            continue
        speedups[name] = {"drake_setting": ours,
                          "bdsim_over_ours": timing.paired(samples[bdsim_best], samples[ours])}
    result["speedups"] = speedups
    return result
