# Section 7.4.1: the sampling and delay limits on the closed-loop frequency.
"""Gain limits of sampling and delay (section 7.4.1): ``limit_sampling`` and ``limit_delay``.

The chapter bounds the closed-loop frequency: omega < omega_sampling / 5 and omega < omega_delay / 3,
with omega_sampling = 1 / T and omega_delay = 1 / delay as in
:func:`~drake_manip.design.max_admissible_omega` (the resonance limit is
:mod:`~drake_manip.figures.resonance_limit`). Each figure runs the unit-mass goal servo at several
omega below and beyond its limit and measures the *deviation*, max |x(t) - x_design(t)| / step,
from the design's closed form (7.22); within :data:`DESIGN_BAND` the loop behaves as designed.

- ``limit_sampling``: the servo sampled every T, its command held, at 0.5, 1, 2.5 and 5.5 times
  1 / (5 T); predicted exactly by :func:`held_command_response`. At 5.5 times (past the stability
  boundary omega T = 1 of zeta = 1) the run diverges and stops with
  :class:`~drake_manip.loops.SimulationDiverged`; its sampled pole, identified from the logged
  samples, is compared with the eigenvalue of the exact discretization.
- ``limit_delay``: the force delayed by Drake's ``DiscreteTimeDelay`` (N = 20 samples a delay),
  predicted by the same recursion with N samples of delay.

With zeta = 1 the sampled loop strays by 4 % of the step at the limit omega T = 0.2, by 10 % from
omega T = 0.47 and is unstable from omega T = 1 (``stable_up_to_ratio`` in the notes); read as
2 pi / T the rule would admit omega T up to 1.26, past that boundary.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import check_positive
from ..analysis import rule_against_exact
from ..design import analyze_second_order, max_admissible_omega, unit_mass_gains
from ..loops import build_one_dof_loop
from . import Comparison, Figure, FigureRun, register
from ._limits import DESIGN_BAND, GOAL, UNLIMITED, deviation, plot_limit, simulate_to_divergence, zeta_or_one
from ._options import PRECISE, duration_or_default

__all__ = ["FIGURE_DELAY", "FIGURE_SAMPLING", "SAMPLING_DIVERGENCE_LIMIT", "diagram_delay",
           "diagram_sampling", "held_command_response", "run_delay", "run_sampling"]

SAMPLING_RATIOS = (0.5, 1.0, 2.5, 5.5)  # omega / (omega_s / 5), omega_s = 1 / T; unstable from 5
SAMPLING_DIVERGENCE_LIMIT = 1e3  # a plant position or velocity 1000 times the step (m, m/s): diverged
DELAY_RATIOS = (0.5, 1.0, 1.5, 3.0)  # omega / (omega_delay / 3)
DELAY = 0.05  # s
DELAY_STEPS = 20
LOGS_PER_PERIOD = 20  # samples of the sampled servo's log per sampling period


def held_command_response(t, *, kp_prime, kv_prime, period, delay_steps=0, x0=0.0, v0=0.0,
                          goal=GOAL):
    """Exact response of the unit mass 1 x'' = u under a held, possibly delayed, servo command.

    The command f'_k = -k'_p (x_k - x_d) - k'_v v_k is computed from the state at
    the sample t_k = k T and applied, held, over [t_{k+N}, t_{k+N+1}) (zero before
    t_N): the sampled servo for N = 0, the delay line N T for N > 0.  Between
    samples the motion is the exact parabola x = x_k + v_k s + u_k s^2 / 2.

    Args:
        t: Times [s] at which to evaluate x.
        kp_prime, kv_prime: Unit-mass gains.
        period: T [s].
        delay_steps: N.
        x0, v0: Initial state.
        goal: x_d.

    Returns:
        ``(x, samples)``: x(t), and a dict of the sample times ``t_k`` and states ``x_k``, ``v_k``.
    """
    t = np.asarray(t, dtype=float)
    n = int(math.floor(t.max() / period + 1e-9)) + 1
    x, v, u = np.empty(n + 1), np.empty(n + 1), np.zeros(n)
    f = np.empty(n)
    x[0], v[0] = x0, v0
    for k in range(n):
        f[k] = -kp_prime * (x[k] - goal) - kv_prime * v[k]
        u[k] = f[k - delay_steps] if k >= delay_steps else 0.0
        x[k + 1] = x[k] + period * v[k] + 0.5 * period**2 * u[k]
        v[k + 1] = v[k] + period * u[k]
    k = np.minimum(np.floor(t / period + 1e-9).astype(int), n - 1)
    s = t - k * period
    return x[k] + v[k] * s + 0.5 * u[k] * s**2, dict(t_k=np.arange(n + 1) * period, x_k=x, v_k=v)



def _held_poles(kp_prime, kv_prime, period, delay_steps=0):
    """Eigenvalues of the held-command loop's sample-to-sample map."""
    T, N = period, delay_steps
    A = np.zeros((2 + N, 2 + N))
    A[0, :2] = [1.0, T]
    A[1, :2] = [0.0, 1.0]
    row = np.array([-kp_prime, -kv_prime])  # f' of the current sample
    if N == 0:
        A[0, :2] += 0.5 * T**2 * row
        A[1, :2] += T * row
    else:
        A[0, 2] += 0.5 * T**2  # the oldest buffered command acts now
        A[1, 2] += T
        for i in range(2, 1 + N):
            A[i, i + 1] = 1.0
        A[1 + N, :2] = row
    return np.linalg.eigvals(A)



def _stability_boundary(is_stable, lo, hi, *, tol=1e-6):
    """The ratio where ``is_stable`` turns False, by bisection on [lo, hi] (nan if it does not)."""
    if not is_stable(lo) or is_stable(hi):
        return float("nan")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if is_stable(mid) else (lo, mid)
    return 0.5 * (lo + hi)



def _sampling_period(period) -> float:
    """The sampling-period option T [s], checked, or 0.02 s."""
    return 0.02 if period is None else check_positive("period", period)



def _sampled_loop(omega: float, zeta: float, period: float):
    """The unit-mass goal servo sampled every ``period`` (its log: :data:`LOGS_PER_PERIOD` a period)."""
    return build_one_dof_loop(name=f"sampled servo T = {period:g} s, omega = {omega:.3g} rad/s",
                              controller="servo", omega=omega, zeta=zeta, desired=GOAL,
                              sampling_period=period, log_period=period / LOGS_PER_PERIOD,
                              plant_params=UNLIMITED)



def _delayed_loop(omega: float, zeta: float):
    """The unit-mass goal servo, its force delayed by :data:`DELAY` in :data:`DELAY_STEPS` samples."""
    return build_one_dof_loop(name=f"servo with a {DELAY:g} s delay, omega = {omega:.3g} rad/s",
                              controller="servo", omega=omega, zeta=zeta, desired=GOAL,
                              delay=DELAY, delay_steps=DELAY_STEPS, plant_params=UNLIMITED)



def diagram_sampling(zeta=None, period=None):
    """The Diagram of the sampled servo at the first ratio of :data:`SAMPLING_RATIOS`, not
    simulated.

    ``zeta``, ``period`` as in :func:`run_sampling`.
    """
    zeta, T = zeta_or_one(zeta), _sampling_period(period)
    omega_max, _ = max_admissible_omega(sampling_period=T)
    return _sampled_loop(SAMPLING_RATIOS[0] * omega_max, zeta, T).diagram



def diagram_delay(zeta=None):
    """The Diagram of the delayed servo at the first ratio of :data:`DELAY_RATIOS`, not
    simulated.

    ``zeta`` as in :func:`run_delay`.
    """
    omega_max, _ = max_admissible_omega(delay=DELAY)
    return _delayed_loop(DELAY_RATIOS[0] * omega_max, zeta_or_one(zeta)).diagram



def run_sampling(duration=None, zeta=None, period=None) -> FigureRun:
    """The sampled servo at omega / (omega_s / 5) in :data:`SAMPLING_RATIOS`, omega_s = 1 / T.

    A run whose plant state passes :data:`SAMPLING_DIVERGENCE_LIMIT` stops with
    :class:`~drake_manip.loops.simulation.SimulationDiverged`; the figure keeps what was logged, notes
    when it stopped (``diverged`` in the notes) and compares the pole identified from the logged
    samples with the exact one.

    Args:
        duration: Simulated time [s] of each run (default 2 s).
        zeta: Designed damping ratio (default 1).
        period: Sampling period T [s] (default 0.02 s).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`; a diverging run keeps what was logged.

    Raises:
        ValueError: A non-positive duration or period, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_SAMPLING.default_duration)
    zeta, T = zeta_or_one(zeta), _sampling_period(period)
    omega_max, _ = max_admissible_omega(sampling_period=T)  # omega_s / 5 = 1 / (5 T)
    runs, results, comparisons, loop0 = {}, {}, [], None
    for r in SAMPLING_RATIOS:
        omega = r * omega_max
        kp1, kv1 = unit_mass_gains(omega, zeta)
        loop = _sampled_loop(omega, zeta, T)
        loop0 = loop0 or loop
        result, err = simulate_to_divergence(loop, duration, positions=[0.0],
                                divergence_limit=SAMPLING_DIVERGENCE_LIMIT * abs(GOAL), **PRECISE)
        s = result["state"]
        design = analyze_second_order(1.0, kv1, kp1).response(s.time, 0.0, 0.0, x_eq=GOAL)
        x_exact, samples = held_command_response(s.time, kp_prime=kp1, kv_prime=kv1, period=T)
        key = f"ratio_{r:g}".replace(".", "_")
        results[key] = result
        item = dict(t=s.time, x=s["x"], omega=omega, diverged=err is not None, deviation=None,
                    diverged_at=None if err is None else err.time)
        unstable = np.max(np.abs(_held_poles(kp1, kv1, T))) >= 1.0
        if not unstable:
            item["deviation"] = deviation(s["x"], design)
            comparisons.append(Comparison(
                f"deviation from (7.22), omega = {r:g} omega_s/5: simulated vs exact held command",
                deviation(x_exact, design), item["deviation"], 1e-6, "=", "7.22, 7.4.1"))
        else:
            # The samples x_k of a two-state loop obey x_{k+1} = a1 x_k + a2 x_{k-1} (about x_d):
            # identify (a1, a2) from the logged samples; its roots are the sampled loop's poles.
            e = s["x"][::LOGS_PER_PERIOD] - GOAL
            e = e[np.abs(e) < 1e5][-12:]  # the last samples logged, the transient gone
            lhs = np.column_stack([e[1:-1], e[:-2]])
            a1, a2 = np.linalg.lstsq(lhs, e[2:], rcond=None)[0]
            measured = float(np.max(np.abs(np.roots([1.0, -a1, -a2]))))
            comparisons.append(Comparison(
                f"|dominant pole| of the sampled loop, omega = {r:g} omega_s/5 (> 1: diverges)",
                float(np.max(np.abs(_held_poles(kp1, kv1, T)))), measured, 1e-6, "=", "7.4.1"))
        runs[r] = item
    for r, relation, where in ((1.0, "<", "at"), (2.5, ">", "beyond")):
        if runs[r]["deviation"] is not None:
            comparisons.append(Comparison(
                f"deviation {where} the limit, omega = {r:g} omega_s/5 (design band {DESIGN_BAND:g})",
                DESIGN_BAND, runs[r]["deviation"], 0.0, relation, "7.4.1"))

    ratios = np.linspace(0.05, 6.0, 120)
    t_grid = np.linspace(0.0, duration, 4001)
    sweep = []
    for r in ratios:
        kp1, kv1 = unit_mass_gains(r * omega_max, zeta)
        x, _ = held_command_response(t_grid, kp_prime=kp1, kv_prime=kv1, period=T)
        sweep.append(deviation(x, analyze_second_order(1.0, kv1, kp1).response(t_grid, 0, 0, x_eq=GOAL)))
    boundary = _stability_boundary(
        lambda r: np.max(np.abs(_held_poles(*unit_mass_gains(r * omega_max, zeta), T))) < 1.0, 0.01, 20.0)
    # The rule beside the exact limit: where the margins of the Drake loop's linear model reach zero.
    exact = rule_against_exact(lambda w: _sampled_loop(w, zeta, T), omega_max)
    comparisons.append(_exact_limit_comparison(exact, boundary * omega_max))

    def plot(fig):
        plot_limit(fig, runs, zeta,
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"rule omega_s/5 = 1/(5T) = {omega_max:.3g} rad/s, "
                                f"exact {exact['exact_omega']:.3g} rad/s", variable="held command",
                    title=f"servo sampled every T = {T:g} s, zeta = {zeta:g}", stable_up_to=boundary)

    return FigureRun(diagram=loop0.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(sampling_period=T, omega_sampling=1 / T, omega_max=omega_max,
                                zeta=zeta, ratios=SAMPLING_RATIOS,
                                stable_up_to_ratio=boundary, stable_up_to_omega_T=boundary * omega_max * T,
                                divergence_limit=SAMPLING_DIVERGENCE_LIMIT * abs(GOAL), rule_vs_exact=exact,
                                diverged={str(r): runs[r].get("diverged_at") for r in runs},
                                **PRECISE))



def run_delay(duration=None, zeta=None) -> FigureRun:
    """A delay of :data:`DELAY` in the actuation, at omega / (omega_delay / 3) in :data:`DELAY_RATIOS`.

    Args:
        duration: Simulated time [s] of each run (default 4 s).
        zeta: Designed damping ratio (default 1).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`; a diverging run keeps what was logged.

    Raises:
        ValueError: A non-positive duration, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_DELAY.default_duration)
    zeta = zeta_or_one(zeta)
    omega_max, _ = max_admissible_omega(delay=DELAY)  # omega_delay / 3 = 1 / (3 delay)
    h = DELAY / DELAY_STEPS
    runs, results, comparisons, loop0 = {}, {}, [], None
    for r in DELAY_RATIOS:
        omega = r * omega_max
        kp1, kv1 = unit_mass_gains(omega, zeta)
        loop = _delayed_loop(omega, zeta)
        loop0 = loop0 or loop
        result, err = simulate_to_divergence(loop, duration, positions=[0.0], **PRECISE)
        s = result["state"]
        design = analyze_second_order(1.0, kv1, kp1).response(s.time, 0.0, 0.0, x_eq=GOAL)
        x_exact, _ = held_command_response(s.time, kp_prime=kp1, kv_prime=kv1, period=h,
                                           delay_steps=DELAY_STEPS)
        results[f"ratio_{r:g}".replace(".", "_")] = result
        item = dict(t=s.time, x=s["x"], omega=omega, diverged=err is not None,
                    deviation=deviation(s["x"], design))
        scale = max(1.0, float(np.max(np.abs(x_exact))))
        comparisons.append(Comparison(
            f"max |x - exact delayed command| / max(1, |x|), omega = {r:g} omega_delay/3", 0.0,
            float(np.max(np.abs(s["x"] - x_exact))) / scale, 1e-6, "=", "7.4.1"))
        runs[r] = item
    comparisons += [
        Comparison(f"deviation within the limit, omega = 0.5 omega_delay/3 (design band {DESIGN_BAND:g})",
                   DESIGN_BAND, runs[0.5]["deviation"], 0.0, "<", "7.4.1"),
        Comparison(f"deviation beyond the limit, omega = 1.5 omega_delay/3 (design band {DESIGN_BAND:g})",
                   DESIGN_BAND, runs[1.5]["deviation"], 0.0, ">", "7.4.1"),
    ]
    ratios = np.linspace(0.1, 3.0, 59)
    t_grid = np.linspace(0.0, duration, 4001)
    sweep = []
    for r in ratios:
        kp1, kv1 = unit_mass_gains(r * omega_max, zeta)
        x, _ = held_command_response(t_grid, kp_prime=kp1, kv_prime=kv1, period=h, delay_steps=DELAY_STEPS)
        sweep.append(deviation(x, analyze_second_order(1.0, kv1, kp1).response(t_grid, 0, 0, x_eq=GOAL)))
    boundary = _stability_boundary(
        lambda r: np.max(np.abs(_held_poles(*unit_mass_gains(r * omega_max, zeta), h, DELAY_STEPS))) < 1.0,
        0.01, 10.0)
    exact = rule_against_exact(lambda w: _delayed_loop(w, zeta), omega_max, hi_ratio=10.0)
    comparisons.append(_exact_limit_comparison(exact, boundary * omega_max))

    def plot(fig):
        plot_limit(fig, runs, zeta,
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"rule omega_delay/3 = {omega_max:.3g} rad/s, "
                                f"exact {exact['exact_omega']:.3g} rad/s", variable="delayed command",
                    title=f"actuation delayed by {DELAY:g} s, zeta = {zeta:g}", stable_up_to=boundary)

    return FigureRun(diagram=loop0.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(delay=DELAY, delay_steps=DELAY_STEPS, omega_delay=1 / DELAY,
                                omega_max=omega_max, zeta=zeta, ratios=DELAY_RATIOS,
                                stable_up_to_ratio=boundary, rule_vs_exact=exact,
                                **PRECISE))


def _exact_limit_comparison(exact, omega_poles):
    """The analysis' exact limit against the boundary of the exact sample-to-sample poles."""
    return Comparison("exact limit omega [rad/s]: margins of the Diagram's linear model reach zero "
                      f"({exact['exact_over_rule']:.3g} x the rule), against the exact poles",
                      omega_poles, exact["exact_omega"], 1e-5 * omega_poles, "=", "7.4.1")



FIGURE_SAMPLING = register(Figure(
    name="limit_sampling", number="7.4.1", title="Gain limit: a sampled servo, omega against omega_s / 5",
    section="7.4.1", equations=("7.22",), run=run_sampling, options=("zeta", "period"),
    default_duration=2.0, min_duration=2.0, diagram=diagram_sampling,
    blocks=("goal x_d", "servo", "model-based portion", "plant")))

FIGURE_DELAY = register(Figure(
    name="limit_delay", number="7.4.1", title="Gain limit: a time delay, omega against omega_delay / 3",
    section="7.4.1", equations=("7.22",), run=run_delay, options=("zeta",), default_duration=4.0, min_duration=4.0,
    diagram=diagram_delay,
    blocks=("goal x_d", "servo", "model-based portion", "time delay", "plant")))
