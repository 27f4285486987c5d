# RESULTS.md from one benchmark run's results: machine, versions, medians, spreads, ratios, targets.
"""The Markdown report of a benchmark run, and the scaling plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .sections import DRAKE, OPEN, OURS_CT, REST

__all__ = ["TARGETS", "evaluate_targets", "other_load", "plot_scaling", "render"]

TARGETS = (
    ("computed torque / Drake, two-link arm, discrete 1 kHz", "<=", 1.0),
    ("computed torque / Drake, two-link arm, continuous", "<=", 1.0),
    ("computed torque / Drake, 7-DOF arm, discrete 1 kHz", "<=", 1.1),
    ("computed torque / Drake, 7-DOF arm, continuous", "<=", 1.1),
    ("operational space control, 7-DOF arm at 1 kHz: real-time factor", ">=", 10.0),
    ("operational space control, 7-DOF arm at 1 kHz: growth of the ratio to Drake with the "
     "singularity and joint-limit handling on", "<=", 0.10),
    ("bdsim / ours, two-link computed torque at equal accuracy", ">=", 20.0),
)
"""The speed targets (issue 6; the handling's cost, issue 13): (what, comparison, bound)."""


def other_load(machine: dict) -> bool:
    """Whether other processes loaded the machine during the run.

    The run keeps one core busy, which puts the 1-minute load average near 1; more than 1.25
    before it, or more than 1.6 at any section's end or after it, means others ran too.
    """
    during = list(machine.get("load_during", [])) + [machine.get("load_after", [0.0])[0]]
    return bool(machine["load_before"][0] > 1.25 or max(during) > 1.6)


def _ms(summary):
    return f"{summary['median'] * 1e3:.1f}"


def _ratio_text(r):
    if r is None:
        return "-"
    w = r["wall"]
    return f"{w['median']:.3f} [{w['q1']:.3f}, {w['q3']:.3f}]"


def evaluate_targets(results: dict) -> list[dict]:
    """Each target with the measured value (median of the paired ratios), met / not met / not measured."""
    sections = results["sections"]
    measured = {}
    for case in sections.get("controllers", {}).get("cases", []):
        kind = "two-link arm" if case["dofs"] == 2 else f"{case['dofs']}-DOF arm"
        ours = case["variants"].get(OURS_CT, {})
        key = f"computed torque / Drake, {kind}, {case['plant']}"
        if "unavailable" in ours:
            measured[key] = (None, ours["unavailable"])
        elif ours.get("ratio_to_drake") is None:
            measured[key] = (None, "ours and Drake's results differ: ratio refused")
        else:
            measured[key] = (ours["ratio_to_drake"]["wall"]["median"], None)
    osc = sections.get("operational_space", {})
    if osc.get("real_time_factor"):
        measured[TARGETS[4][0]] = (osc["real_time_factor"]["median"], None)
    elif osc:
        measured[TARGETS[4][0]] = (None, osc.get("not_measured") or "the controller did not track")
    cost = osc.get("handling_cost")
    if cost:
        measured[TARGETS[5][0]] = (cost["growth"], None)
    elif osc:
        measured[TARGETS[5][0]] = (None, osc.get("not_measured") or "no unhandled or no Drake run")
    bd = sections.get("bdsim", {})
    if bd:
        speed = (bd.get("speedups") or {}).get(OURS_CT)
        if speed:
            measured[TARGETS[6][0]] = (speed["bdsim_over_ours"]["wall"]["median"], None)
        else:
            why = bd.get("not_measured") or bd.get("refused") or (
                (bd.get("unavailable") or {}).get(OURS_CT)) or "no setting met the accuracy limit"
            measured[TARGETS[6][0]] = (None, why)
    out = []
    for what, op, bound in TARGETS:
        value, why = measured.get(what, (None, "not measured in this run"))
        met = None if value is None else (value <= bound if op == "<=" else value >= bound)
        out.append({"target": what, "bound": f"{op} {bound:g}", "value": value, "met": met,
                    "note": why})
    return out


def plot_scaling(scaling: dict, path: Path) -> Path | None:
    """Controller cost per step against the number of joints (log-log), with the fitted power laws."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 5.6))
    drawn = False
    for name, by_dofs in scaling["points"].items():
        xs = sorted(int(n) for n, p in by_dofs.items() if "cost_per_step_us" in p)
        if not xs:
            continue
        ys = [by_dofs[str(n)]["cost_per_step_us"] for n in xs]
        lo = [by_dofs[str(n)]["cost_per_step_us"] - by_dofs[str(n)]["q1_us"] for n in xs]
        hi = [by_dofs[str(n)]["q3_us"] - by_dofs[str(n)]["cost_per_step_us"] for n in xs]
        fit = scaling["fits"].get(name)
        label = name if fit is None else f"{name} (exponent {fit['exponent']:.2f})"
        line = ax.errorbar(xs, ys, yerr=[np.maximum(lo, 0), np.maximum(hi, 0)], marker="o",
                           capsize=3, linestyle="none", label=label)
        if fit is not None:
            grid = np.linspace(min(xs), max(xs), 50)
            ax.plot(grid, fit["coefficient_us"] * grid ** fit["exponent"], linestyle="--",
                    color=line[0].get_color())
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xscale("log")
    ax.set_yscale("log")
    dofs = sorted({int(n) for by in scaling["points"].values() for n in by})
    ax.set_xticks(dofs)
    ax.set_xticklabels([str(n) for n in dofs])
    ax.minorticks_off()
    ax.set_xlabel("degrees of freedom")
    ax.set_ylabel("controller cost per step [us]\n(closed loop - open loop at rest)")
    ax.set_title("Controller cost per step against DOF (discrete plant, 1 kHz)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=1)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _machine_lines(results):
    m, v = results["machine"], results["versions"]
    lines = [
        f"- CPU: {m['cpu_model']}, {m['cores']} cores visible ({m['affinity']} usable by this process)",
        f"- Load average (1, 5, 15 min) before: {', '.join(f'{x:.2f}' for x in m['load_before'])}; "
        f"after: {', '.join(f'{x:.2f}' for x in m['load_after'])}",
        f"- Wall time of the run: {m['run_seconds']:.0f} s",
    ]
    if m.get("load_during"):
        lines.insert(2, "- Load average (1 min) at the end of each section: "
                     + ", ".join(f"{x:.2f}" for x in m["load_during"]))
    if other_load(m):
        lines.append("- **Measured with other load on the machine** (other processes: the "
                     "load average exceeded what this run alone puts on it); ratios are paired per "
                     "repetition to cancel it, absolute times and spreads are inflated.")
    lines.append("- Versions: " + ", ".join(f"{k} {val}" for k, val in v.items()))
    src = results.get("source")
    if src:
        modified = (f"; library files modified in the working tree: {', '.join(src['modified'])}"
                    if src["modified"] else "")
        lines.append(f"- drake_manip at commit {src['commit']}{modified}")
    return lines


def _controllers_lines(sec):
    lines = ["## 1-2. Our controllers against Drake's C++ InverseDynamicsController, and the open-loop floor",
             "",
             "Same plant (bare MultibodyPlant, no SceneGraph), same gains (k_p = 100, k_v = 20, k_i = 0), "
             "same desired trajectory (Drake's C++ `Sine`), same initial state, Drake's default "
             "`SimulatorConfig` (RK3, accuracy 1e-4, max step 0.1 s); times are of `AdvanceTo` over the "
             "duration. Ratio: per repetition, median [quartiles]. Overhead: (closed - open) / open, over "
             "the issue's open loop (zero torque from rest: the arm falls) and, for the discrete plant, "
             "over the open loop at rest (zero torque, gravity off: the plant's own cost per step, "
             "since a falling 7-DOF arm runs into its joint limits and the limit constraints of the "
             "discrete solver cost more than a controller). "
             "Same result: the final positions agree with Drake's controller (1e-6 rad discrete, 1e-3 "
             "rad continuous, 1e-2 rad for a sampled controller); a ratio is only given if they do.",
             ""]
    for case in sec.get("cases", []):
        lines += [f"### {case['arm']} ({case['dofs']} DOF), {case['plant']} plant, {case['duration']:g} s"
                  + (f" ({case['steps']} steps)" if case["steps"] else ""), "",
                  "| variant | median wall [ms] | spread (IQR/median) | median CPU [ms] | real-time factor "
                  "| ratio to Drake | overhead over open loop (falls) | overhead over open loop at rest "
                  "| same result (max diff, rad) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for name, v in case["variants"].items():
            if "unavailable" in v:
                lines.append(f"| {name} | not measured: {v['unavailable']} | | | | | | | |")
                continue
            floor = name in (OPEN, REST)
            ratio = "1" if name == DRAKE else ("-" if floor else _ratio_text(v.get("ratio_to_drake")))
            over = "-" if floor else _ratio_text(v.get("overhead_over_open_loop"))
            rest = "-" if floor else _ratio_text(v.get("overhead_over_rest"))
            same = ("-" if floor else
                    f"{'yes' if v['same_result'] else 'NO'} ({v['final_difference_from_drake']:.1e})")
            lines.append(f"| {name} | {_ms(v['wall'])} | {v['wall']['spread']:.1%} | {_ms(v['cpu'])} | "
                         f"{v['real_time_factor']:.1f} | {ratio} | {over} | {rest} | {same} |")
        lines.append("")
    for item in sec.get("not_measured", []):
        lines.append(f"- Not measured: {item}")
    return lines + [""]


def _levers_lines(sec):
    lines = ["## Speed levers (issue 6, \"How to get there\")", "",
             "Computed torque implemented as one Python LeafSystem with every lever "
             "(`benchmarks.levers.LeverComputedTorque`, \"all levers\"), then with one lever off at a "
             "time, and compositions of the library's and Drake's blocks; discrete plant at 1 kHz. "
             "Cost per step: (closed loop - open loop at rest) wall time / steps, median [quartiles] "
             "over paired repetitions.", ""]
    for case in sec.get("cases", []):
        lines += [f"### {case['arm']} ({case['dofs']} DOF), {case['duration']:g} s, {case['steps']} steps", "",
                  "| variant | median wall [ms] | cost per step [us] | ratio to all levers | ratio to Drake |",
                  "|---|---|---|---|---|"]
        for name, v in case["variants"].items():
            if "unavailable" in v:
                lines.append(f"| {name} | not measured: {v['unavailable']} | | | |")
                continue
            if name == REST:
                lines.append(f"| {name} | {_ms(v['wall'])} | 0 | - | - |")
                continue
            c = v["cost_per_step_us"]["wall"]
            lines.append(f"| {name} | {_ms(v['wall'])} | {c['median']:.1f} [{c['q1']:.1f}, {c['q3']:.1f}] | "
                         f"{_ratio_text(v['ratio_to_all_levers'])} | {_ratio_text(v['ratio_to_drake'])} |")
        lines.append("")
    return lines


def _bdsim_lines(sec):
    lines = ["## 4. Against bdsim + roboticstoolbox-python (two-link computed torque, equal accuracy)", ""]
    if not sec:
        return lines + ["Not run in this configuration.", ""]
    if "not_measured" in sec:
        return lines + [f"Not measured: {sec['not_measured']}", ""]
    v = sec["versions"]
    chk = sec["physics_check"]
    lines += [f"bdsim {v['bdsim']}, roboticstoolbox-python {v['roboticstoolbox-python']}, "
              f"spatialmath-python {v['spatialmath-python']}, scipy {v['scipy']}. The bdsim diagram: "
              "TIME -> FUNCTION (q_d, q_d', q_d'') -> SUM/GAIN servo -> rtb IDYN -> rtb FDYN (DHRobot, "
              "point masses, gravity in the plane), integrated by scipy's solve_ivp.", "",
              f"Physics cross-check over {chk['states']} random states (max abs difference, Drake vs rtb): "
              f"M(q) {chk['mass_matrix']:.1e}, g(q) {chk['gravity']:.1e}, C(q,q')q' + g(q) {chk['bias']:.1e}; "
              f"desired trajectory {chk['trajectory']:.1e}: "
              f"{'agree' if sec['physics_agree'] else 'DISAGREE (no ratio reported)'}.", ""]
    if "refused" in sec:
        return lines + [sec["refused"], ""]
    lines += [f"Accuracy: each run's positions within {sec['limit']:g} rad of the reference solution at 51 "
              f"times over {sec['duration']:g} s (closed-form e'' + k_v e' + k_p e = 0; a Drake RK5 run at "
              f"accuracy 1e-12 differs from it by {sec['reference_check']:.1e} rad). Each simulator and "
              "method runs at the loosest tolerance of a ladder (1e-2 ... 1e-11; bdsim rtol = atol) that "
              "meets the limit, and Drake's RK5 also without error control at the fewest equal steps per "
              "sample interval (1, 2, 3, 4, 5, 6, 8, ...; a Drake run stops at every sample time, scipy "
              "interpolates its dense output there) that meets it; the fastest passing setting of each "
              "is compared.", "",
              "| simulator | setting | median wall [ms] | spread | max error [rad] | derivative evaluations "
              "| wall per evaluation [us] |", "|---|---|---|---|---|---|---|"]
    for key, c in sec["candidates"].items():
        n = c.get("derivative_evaluations")
        per = "-" if not n else f"{c['wall']['median'] * 1e6 / n:.1f}"
        lines.append(f"| {c['simulator']} | {key.split(' | ', 1)[1]} | {_ms(c['wall'])} | "
                     f"{c['wall']['spread']:.1%} | {c['max_error']:.1e} | {n if n else '-'} | {per} |")
    lines += ["", f"Fastest bdsim setting: {sec['bdsim_best']}.", "",
              "| ours | fastest setting | bdsim time / ours (median [quartiles]) |", "|---|---|---|"]
    for name, s in sec["speedups"].items():
        if s is None:
            lines.append(f"| {name} | - | not measured |")
        else:
            lines.append(f"| {name} | {s['drake_setting'].split(' | ', 1)[1]} | {_ratio_text(s['bdsim_over_ours'])} |")
    for name, why in (sec.get("unavailable") or {}).items():
        lines.append(f"| {name} | not measured: {why} | |")
    return lines + [""]


def _osc_lines(osc):
    lines = ["## 3. Operational space control, 7-DOF arm at 1 kHz", ""]
    if "not_measured" in osc:
        return lines + [f"Not measured: {osc['not_measured']}", ""]
    lines += [f"{osc['arm']}, {osc['plant']} plant, {osc['duration']:g} s; task: {osc['task']}. "
              f"The desired motion comes from drake_manip's `TaskTrajectorySource` (for the held "
              f"orientation Drake's C++ `TrajectorySource` and `AffineSystem`s) and is "
              f"part of the loop's cost. Largest final task error {osc['final_task_error']:.1e} (rad, m) "
              f"({'tracks' if osc['tracks'] else 'DOES NOT track: no real-time factor reported'}).", "",
              "| | median wall [ms] | spread | real-time factor | overhead over open loop at rest |",
              "|---|---|---|---|---|",
              f"| open loop at rest | {_ms(osc['open_loop_at_rest_wall'])} | "
              f"{osc['open_loop_at_rest_wall']['spread']:.1%} | "
              f"{osc['duration'] / osc['open_loop_at_rest_wall']['median']:.1f} | - |"]
    for name, v in osc["variants"].items():
        r = v["real_time_factor"]
        lines.append(f"| {name} | {_ms(v['wall'])} | {v['wall']['spread']:.1%} | "
                     + ("-" if r is None else f"{r['median']:.1f} [{r['q1']:.1f}, {r['q3']:.1f}]")
                     + f" | {_ratio_text(v['overhead_over_rest'])} |")
    cost = osc.get("handling_cost")
    if cost:
        lines += ["", f"The singularity and joint-limit handling's cost: ratio to Drake's C++ "
                  f"InverseDynamicsController {cost['ratio_to_drake_handling_on']:.2f} with it, "
                  f"{cost['ratio_to_drake_handling_off']:.2f} without; growth (paired per "
                  f"repetition) {cost['growth']:+.1%} [{cost['growth_q1']:+.1%}, "
                  f"{cost['growth_q3']:+.1%}] against the limit {cost['limit']:.0%}."]
    return lines + [""]


def _scaling_lines(sec, plot_name):
    lines = ["## 5. Scaling: controller cost per step against DOF", "",
             f"Discrete plant at 1 kHz, {sec['duration']:g} s ({sec['steps']} steps); cost per step = "
             "(closed loop - open loop at rest) / steps, median [quartiles] over paired repetitions. "
             "14 DOF = two 7-DOF arms in one plant (operational space: one controller per arm, each "
             "on its own 7-DOF control model). Fit: cost = c n^p by least squares in log-log.", "",
             "| controller | " + " | ".join(f"{n} DOF [us]" for n in (2, 7, 14)) + " | exponent p |",
             "|---|---|---|---|---|"]
    for name, by_dofs in sec["points"].items():
        cells = []
        for n in ("2", "7", "14"):
            p = by_dofs.get(n)
            if p is None:
                cells.append("-")
            elif "unavailable" in p:
                cells.append("not measured")
            else:
                cells.append(f"{p['cost_per_step_us']:.1f} [{p['q1_us']:.1f}, {p['q3_us']:.1f}]")
        fit = sec["fits"].get(name)
        exponent = "-" if fit is None else f"{fit['exponent']:.2f}"
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {exponent} |")
    lines.append("")
    if plot_name:
        lines += [f"![cost per step against DOF]({plot_name})", ""]
    for item in sec.get("not_measured", []):
        lines.append(f"- Not measured: {item}")
    return lines + [""]


def _profile_lines(sec):
    lines = ["## Profiles (pyinstrument)", ""]
    if "profiles" not in sec:
        return lines + [f"Not measured: {sec.get('not_measured')}", ""]
    for p in sec["profiles"]:
        lines += [f"### {p['controller']}, {p['arm']}, {p['duration']:g} s at 1 kHz "
                  f"(profile in `profiles/{p['file']}`)" if p["file"] else
                  f"### {p['controller']}, {p['arm']}, {p['duration']:g} s at 1 kHz", "",
                  "| function | self time [ms] | share |", "|---|---|---|"]
        for t in p["top_self"]:
            lines.append(f"| `{t['function']}` | {t['self_s'] * 1e3:.1f} | {t['share']:.1%} |")
        lines.append("")
    for item in sec.get("not_measured", []):
        lines.append(f"- Not measured: {item}")
    return lines + [""]


def render(results: dict, *, plot_name: str | None = None, notes: str = "") -> str:
    """The RESULTS.md text of one run."""
    s = results["sections"]
    lines = ["# drake_manip benchmarks", "",
             f"Written by `make bench` (`python -m benchmarks.run`) on {results['finished']}; "
             f"configuration `{results['config']['name']}`. Every number is from this one run; "
             "ratios are paired per repetition (variants interleaved, order shuffled), then the median "
             "and quartiles over the repetitions are given.", "", "## Machine", ""]
    lines += _machine_lines(results) + ["", "## Targets (issue 6)", "",
                                        "| target | bound | measured | met |", "|---|---|---|---|"]
    for t in results["targets"]:
        met = "not measured" if t["met"] is None else ("met" if t["met"] else "NOT met")
        value = "-" if t["value"] is None else f"{t['value']:.3g}"
        note = f" ({t['note']})" if t["note"] else ""
        lines.append(f"| {t['target']} | {t['bound']} | {value} | {met}{note} |")
    lines.append("")
    if notes:
        lines += [notes.strip(), ""]
    if "controllers" in s:
        lines += _controllers_lines(s["controllers"])
    if "operational_space" in s:
        lines += _osc_lines(s["operational_space"])
    if "bdsim" in s:
        lines += _bdsim_lines(s["bdsim"])
    if "scaling" in s:
        lines += _scaling_lines(s["scaling"], plot_name)
    if "levers" in s:
        lines += _levers_lines(s["levers"])
    if "profile" in s:
        lines += _profile_lines(s["profile"])
    return "\n".join(lines).rstrip() + "\n"
