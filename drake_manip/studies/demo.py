# The studies the demo runs: the three gain limits of 7.4.1 as stability maps, a Monte Carlo against (7.65).
"""The demo's studies, each with what it compares against the chapter.

- ``sampling_map``: ``limit_sampling`` over omega and T; the measured
  boundary (the first grid omega that is not stable, per T) against the
  exact one of the held servo, omega T = c_s(zeta) (7.4.1);
- ``delay_map``: ``limit_delay`` over omega and tau, against the exact delay
  boundary omega tau = c_d(zeta);
- ``resonance_map``: ``limit_resonance`` over omega and the stiffness k; the
  link's overshoot beyond the design's (none at zeta = 1) against the rule
  omega < omega_res / 2;
- ``computed_torque_mass_error``: computed torque on the two-link arm with
  M^ = s M, g^ = s g, s ~ uniform(0.8, 1.2): each run's steady-state error
  against the rest state of (7.65), e = (s - 1) / (s k'_p) M(q)^-1 g(q) at
  q = q_d + e (the closed forms of (7.53)).

:func:`run_demo_studies` writes ``<out>/studies/<name>/`` (``results.parquet``,
``study.json``, the plots, ``summary.json``) at a size that runs in about a
minute on two cores.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from ..design import two_link_terms
from .boundaries import delay_boundary, sampled_boundary
from .plots import write_plots
from .study import Study

__all__ = ["DEMO_STUDIES", "predicted_mass_error", "run_demo_studies"]

DEMO_STUDIES = {
    "sampling_map": dict(scenario="limit_sampling", duration=1.2,
                         params={"omega": "4..400:13", "period": "0.005..0.04:6", "zeta": 1.0}),
    "delay_map": dict(scenario="limit_delay", duration=2.5,
                      params={"omega": "2..60:10", "delay": "0.02..0.1:5", "zeta": 1.0}),
    "resonance_map": dict(scenario="limit_resonance", duration=2.5,
                          params={"omega": "1..16:7", "stiffness": "4..64:5", "zeta": 1.0}),
    "computed_torque_mass_error": dict(scenario="computed_torque", duration=1.5, samples=12, seed=1,
                                       params={"mass_scale": "uniform(0.8,1.2)", "omega": 10.0,
                                               "initial_error": 0.0}),
}
"""The demo's studies: name -> Study arguments."""


def predicted_mass_error(mass_scale: float, omega: float, q_d=(0.0, 0.0)) -> np.ndarray:
    """The two-link arm's steady error under computed torque with every mass scaled (7.65).

    Solves e = (s - 1) / (s k'_p) M(q)^-1 g(q), q = q_d + e, by fixed-point iteration.

    Args:
        mass_scale: s, with M^ = s M and g^ = s g.
        omega: The designed frequency, k'_p = omega^2 (7.27).
        q_d: The goal [rad].
    """
    q_d = np.asarray(q_d, dtype=float)
    e = np.zeros(2)
    for _ in range(200):
        terms = two_link_terms(q_d + e)
        e_next = (mass_scale - 1.0) / (mass_scale * omega**2) * np.linalg.solve(terms.M, terms.g)
        if np.max(np.abs(e_next - e)) < 1e-15:
            return e_next
        e = e_next
    return e


def _boundary_check(table, fixed, exact_omega):
    """Per value of ``fixed``: the first grid omega not stable, and the exact boundary."""
    rows = []
    for value, group in table.groupby(fixed):
        group = group.sort_values("omega")
        omegas = group["omega"].to_numpy(dtype=float)
        unstable = ~group["stable"].to_numpy(dtype=bool)
        step = omegas[1] / omegas[0]
        first = float(omegas[np.argmax(unstable)]) if unstable.any() else float("nan")
        exact = exact_omega(value)
        rows.append(dict(quantity=f"first omega not stable at {fixed} = {value:.3g}",
                         equation="7.4.1", predicted=exact, measured=first,
                         tolerance=float(exact * (step - 1.0)), relation="within a grid step",
                         agrees=bool(exact / step <= first <= exact * step)))
    return rows


def _comparisons(name, study, table):
    zeta = float(study.params["zeta"].values[0]) if "zeta" in study.params else 1.0
    if name == "sampling_map":
        c = sampled_boundary(zeta)
        return _boundary_check(table, "period", lambda T: c / T)
    if name == "delay_map":
        c = delay_boundary(zeta)
        return _boundary_check(table, "delay", lambda tau: c / tau)
    if name == "resonance_map":
        rows = []
        for k, group in table.groupby("stiffness"):
            rule = 0.5 * np.sqrt(k / 0.2)  # omega_res / 2 = sqrt(k / I_L) / 2, I_L = 0.2 kg m^2
            inside = group[group["omega"] <= rule]
            if len(inside):
                worst = float(inside["link_overshoot"].max())
                rows.append(dict(quantity=f"largest link overshoot within omega_res / 2, k = {k:.3g}",
                                 equation="7.4.1", predicted=0.1, measured=worst, tolerance=0.0,
                                 relation="<", agrees=bool(worst < 0.1)))
        return rows
    rows = []
    errors = []
    omega = float(study.params["omega"].values[0])
    for _, r in table.iterrows():
        e = predicted_mass_error(r["mass_scale"], omega)
        measured = np.array([r["steady_state_error_q1"], r["steady_state_error_q2"]])
        errors.append(float(np.max(np.abs(measured - e)) / np.max(np.abs(e))))
    rows.append(dict(quantity=f"largest relative difference of the {len(table)} steady errors "
                     "from (7.65), each for its own mass_scale", equation="7.65", predicted=0.0,
                     measured=max(errors), tolerance=1e-3, relation="=",
                     agrees=bool(max(errors) <= 1e-3)))
    return rows


def _mass_error_plot(study, table, out: Path) -> Path:
    import matplotlib.pyplot as plt

    omega = float(study.params["omega"].values[0])
    s = np.linspace(0.8, 1.2, 81)
    pred = np.array([predicted_mass_error(x, omega) for x in s])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for j in range(2):
        ax.plot(s, pred[:, j], color=f"C{j}", label=f"(7.65) at rest, joint {j + 1}")
        ax.plot(table["mass_scale"], table[f"steady_state_error_q{j + 1}"], "o", color=f"C{j}",
                markerfacecolor="none", label=f"simulated runs, joint {j + 1}")
    ax.axhline(0.0, color="gray", linewidth=0.8)
    ax.set_xlabel("mass_scale s (M^ = s M, g^ = s g)")
    ax.set_ylabel("steady-state error e = q - q_d [rad]")
    ax.set_title(f"computed torque on the two-link arm, omega = {omega:g} rad/s: "
                 f"{len(table)} Monte Carlo runs", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    path = out / "steady_state_error.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_demo_studies(out, *, executor: str = "processes", workers=None, names=None,
                     progress=None) -> list[Path]:
    """Runs :data:`DEMO_STUDIES` (or the ones named) into ``<out>/studies/<name>/``.

    Args:
        out: The demo's output folder.
        executor, workers: As :meth:`~drake_manip.studies.Study.run`.
        names: Studies to run (default: all).
        progress: ``progress(name)`` before each study.

    Returns:
        The ``summary.json`` paths.
    """
    written = []
    for name in names or DEMO_STUDIES:
        if progress is not None:
            progress(name)
        spec = dict(DEMO_STUDIES[name])
        folder = Path(out) / "studies" / name
        study = Study(spec.pop("scenario"), spec.pop("params"), **spec)
        start = time.perf_counter()
        table = study.run(executor=executor, workers=workers, out=folder)
        seconds = time.perf_counter() - start
        plots = write_plots(study, table, folder,
                            metric="link_overshoot" if name == "resonance_map" else None)
        if name == "computed_torque_mass_error":
            plots.insert(0, _mass_error_plot(study, table, folder))
        summary = dict(name=name, scenario=study.scenario.name, doc=study.scenario.doc,
                       spec=study.spec, runs=len(table), seconds=seconds,
                       stable=int(table["stable"].astype(bool).sum()),
                       diverged=int(table["diverged"].astype(bool).sum()),
                       plots=[p.name for p in plots],
                       comparisons=_comparisons(name, study, table))
        path = folder / "summary.json"
        path.write_text(json.dumps(summary, indent=2, default=float) + "\n")
        written.append(path)
    return written
